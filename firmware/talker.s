; talker.s -- RAM-resident EEPROM programmer for the MC68HC11E9 bootstrap mode.
;
; The bootstrap ROM receives this program over the SCI (sync $FF, every byte
; echoed), stores it at $0000 and jumps to it when RxD has been idle for about
; four character times. The SCI is left set up by the ROM (7812 or 1200 baud).
; The talker says hello ("TK1") and then serves frames from the host:
;   'W' addr_hi addr_lo len data[len] sum  -> erase, program, read back
;   'R' addr_hi addr_lo len sum            -> read
; sum makes the frame's bytes add up to 0 mod 256. The reply is the command in
; lower case with the same address and length, the bytes read back and a sum;
; '?' answers a frame with a bad sum, length or address. Any other byte where a
; command is expected is ignored, which lets the host resynchronise by sending
; zeros. Writes are allowed only inside the EEPROM ($B600-$B7FF) or to CONFIG.
; Constants: dogbot/hardware/protocol.py (checked by tests/firmware).

        .equ CMD_WRITE,        0x57
        .equ CMD_READ,         0x52
        .equ REPLY_BAD_FRAME,  0x3F
        .equ MAX_BLOCK,        16
        .equ PROGRAM_CYCLES,   20000            ; 10 ms at E = 2 MHz, per erase and per program
        .equ EEPROM_BASE,      0xB600
        .equ EEPROM_END,       0xB800
        .equ CONFIG_ADDRESS,   0x103F

        .equ REGS,   0x1000
        .equ TCNT,   0x0E
        .equ TOC5,   0x1E
        .equ TFLG1,  0x23
        .equ SCSR,   0x2E
        .equ SCDR,   0x2F
        .equ BPROT,  0x35
        .equ PPROG,  0x103B                     ; absolute: extended stores keep X = REGS
        .equ OC5F,   0x08
        .equ RDRF,   0x20
        .equ TDRE,   0x80
        .equ PP_ERASE_LATCH,   0x16             ; BYTE | ERASE | EELAT
        .equ PP_PROGRAM_LATCH, 0x02             ; EELAT
        .equ EPGM,   0x01

        .equ sum,    0x0180                     ; running sum of the frame
        .equ cnt,    0x0181                     ; bytes left to program
        .equ src,    0x0182                     ; word: next data byte in buf
        .equ buf,    0x0190                     ; cmd, addr hi, addr lo, len, data, sum
        .equ STACK_TOP, 0x01FF

        .section .text
        .globl _start
_start:
        lds     #STACK_TOP
        ldx     #REGS
        clr     BPROT,x         ; special mode: EEPROM and CONFIG protection may be lifted now
        ldy     #hello
1:      ldaa    0,y
        bsr     putc
        iny
        cpy     #hello+3
        blo     1b

frame:
        clr     sum
        ldy     #buf
        bsr     getc
        staa    0,y
        cmpa    #CMD_WRITE
        beq     2f
        cmpa    #CMD_READ
        bne     frame           ; not a command: skip it
2:      ldab    #3              ; address and length
3:      iny
        bsr     getc
        staa    0,y
        decb
        bne     3b
        ldab    buf+3
        beq     bad
        cmpb    #MAX_BLOCK
        bhi     bad
        ldaa    buf
        cmpa    #CMD_WRITE
        bne     4f
5:      iny                     ; the data of a write
        bsr     getc
        staa    0,y
        decb
        bne     5b
4:      bsr     getc            ; the frame's sum
        tst     sum
        bne     bad
        ldaa    buf
        cmpa    #CMD_WRITE
        bne     reply
        ; a write must stay inside the EEPROM, or be the one CONFIG byte
        ldd     buf+1
        cpd     #CONFIG_ADDRESS
        bne     6f
        ldab    buf+3
        cmpb    #1
        beq     write
        bra     bad
6:      cpd     #EEPROM_BASE
        blo     bad
        addb    buf+3
        adca    #0
        bcs     bad             ; past $FFFF: the sum wraps below EEPROM_END
        cpd     #EEPROM_END
        bhi     bad
write:
        ldy     buf+1
        ldaa    buf+3
        staa    cnt
        ldd     #buf+4
        std     src
7:      pshy
        ldy     src
        ldaa    0,y
        iny
        sty     src
        puly
        bsr     program
        iny
        dec     cnt
        bne     7b

reply:
        clr     sum
        ldaa    buf
        oraa    #0x20           ; 'W' -> 'w', 'R' -> 'r'
        bsr     putc
        ldaa    buf+1
        bsr     putc
        ldaa    buf+2
        bsr     putc
        ldaa    buf+3
        bsr     putc
        ldy     buf+1
        ldab    buf+3
8:      ldaa    0,y             ; read back what the EEPROM now holds
        bsr     putc
        iny
        decb
        bne     8b
        ldaa    sum
        nega
        bsr     putc
        bra     frame

bad:
        ldaa    #REPLY_BAD_FRAME
        bsr     putc
        bra     frame

getc:
        brclr   SCSR,x,#RDRF,getc
        ldaa    SCDR,x
        bra     add

putc:
        brclr   SCSR,x,#TDRE,putc
        staa    SCDR,x
add:    psha
        adda    sum
        staa    sum
        pula
        rts

; Program A into the EEPROM byte at Y: byte erase, then program, 10 ms each.
; A byte that already holds the value is left alone (no wear, no time).
program:
        cmpa    0,y
        beq     9f
        psha
        ldab    #PP_ERASE_LATCH
        stab    PPROG
        staa    0,y             ; any data: latches the address to erase
        ldab    #PP_ERASE_LATCH|EPGM
        stab    PPROG
        bsr     wait
        clr     PPROG
        pula
        cmpa    #0xFF           ; erased already reads $FF
        beq     9f
        ldab    #PP_PROGRAM_LATCH
        stab    PPROG
        staa    0,y
        ldab    #PP_PROGRAM_LATCH|EPGM
        stab    PPROG
        bsr     wait
        clr     PPROG
9:      rts

; 10 ms on the free-running timer, polling the OC5 flag (no interrupts in bootstrap mode).
wait:
        ldd     TCNT,x
        addd    #PROGRAM_CYCLES
        std     TOC5,x
        ldaa    #OC5F
        staa    TFLG1,x
1:      brclr   TFLG1,x,#OC5F,1b
        rts

hello:
        .ascii  "TK1"
