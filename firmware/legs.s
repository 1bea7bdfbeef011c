; legs.s -- dogbot leg firmware for one MC68HC11E9 board (8 MHz crystal, E = 2 MHz).
;
; Runs from the 512-byte EEPROM at $B600; BUFFALO jumps here at reset when PE0
; is high. Each frame (20 ms) OC1 raises the three servo pins PA6..PA4 and its
; interrupt prepares that very frame: it takes a command latched from PC1:PC0 by
; the STRA strobe, picks its stroke by the leg's phase bit (a swing runs an air
; or a ground stroke and toggles the bit; STOP puts the bit back at the leg's
; start phase), interpolates the stroke's keyframes, clamps every joint to
; its safe limits, mirrors the positions of a right-side leg, then sets OC2..OC4
; to drop the pins after the pulse widths and reports "running" on PB0. The
; work ends well inside the shortest pulse (1.2 ms), so a strobe anywhere in a
; frame starts its stroke with the next frame. The main loop only sleeps and
; feeds the COP after each interrupt (OC5 adds a half-frame wake-up).
; Protocol: firmware/PROTOCOL.md; the numbers below must equal
; dogbot/hardware/protocol.py, and the stroke tables (keyframes.inc) are
; generated from dogbot/legtables.py (tests/firmware/test_equates.py checks both).
;
; GNU as for m68hc11: "#$FF" is a symbol, so hex is written 0xFF; "*var" is
; direct addressing (RAM variables live in page 0); indexed offsets are 8-bit.

; ---- protocol constants (mirrored in dogbot/hardware/protocol.py) ----------
        .equ STOP,              0
        .equ FORWARD_SWING,     1
        .equ BACKWARD_SWING,    2
        .equ INVALID,           3
        .equ FRAME_CYCLES,      40000
        .equ HALF_FRAME_CYCLES, 20000
        .equ WATCHDOG_FRAMES,   50
        .equ POSITION_MAX,      250
        .equ PULSE_MIN_CYCLES,  2000
        .equ PIN_RUNNING,       0x01
        .equ PIN_COMMAND_MASK,  0x03
        .equ JOINT_PIN_MASK,    0x70            ; PA6 hip, PA5 shoulder, PA4 knee
        .equ EEPROM_BASE,       0xB600
        .equ LEG_ID_ADDRESS,    0xB602

; ---- on-chip registers (offsets from REGS, used as n,x) ---------------------
        .equ REGS,   0x1000
        .equ PIOC,   0x02
        .equ PORTB,  0x04
        .equ PORTCL, 0x05
        .equ DDRC,   0x07
        .equ OC1M,   0x0C
        .equ OC1D,   0x0D
        .equ TCNT,   0x0E
        .equ TOC1,   0x16
        .equ TOC2,   0x18
        .equ TOC3,   0x1A
        .equ TOC4,   0x1C
        .equ TOC5,   0x1E
        .equ TCTL1,  0x20
        .equ TMSK1,  0x22
        .equ TFLG1,  0x23
        .equ COPRST, 0x103A                     ; absolute: written with extended stores

        .equ OC1F,   0x80
        .equ OC5F,   0x08
        .equ TCTL1_CLEAR_234, 0xA8              ; OC2/OC3/OC4 drive their pin low on match

; ---- BUFFALO's RAM jump table: the ROM vectors point here -------------------
        .equ PV_TOC5, 0x00D3
        .equ PV_TOC1, 0x00DF
        .equ PV_ILLOP, 0x00F7   ; BUFFALO's ROM sends an illegal opcode, a COP reset and a
        .equ PV_COP,  0x00FA    ; clock-monitor reset here too; it jumps to $B600 at power-up
        .equ PV_CLM,  0x00FD    ; before it fills this table, so these slots are ours to fill
        .equ JMP_EXT, 0x7E

; ---- RAM variables (page 0) -------------------------------------------------
        .equ cmd,     0x00      ; command being run (or last run): 0..2
        .equ right,   0x01      ; 1 on a right-side leg: mirror every joint
        .equ running, 0x02      ; 1 while a stroke has keyframes left
        .equ kframe,  0x03      ; frames done in the current keyframe
        .equ silent,  0x04      ; frames since the last strobe (saturates)
        .equ joint,   0x06      ; joint index in the interpolation loop
        .equ down,    0x07      ; 1 while the current joint moves to a lower position
        .equ nframes, 0x08      ; word: current keyframe's length, high byte 0 (IDIV divisor)
        .equ kf,      0x0A      ; word: address of the current keyframe
        .equ start,   0x10      ; 3 bytes: positions when the keyframe began
        .equ cur,     0x13      ; 3 bytes: positions of the frame being prepared
        .equ pend_pb, 0x1E      ; PB0 value of this frame
        .equ phase,   0x1F      ; the phase bit: 0 AIR, 1 GROUND (a swing picks its stroke by it)
        .equ home,    0x20      ; the leg's start phase: bit 0 XOR bit 1 of its id (LF, RH: AIR)
        .equ STACK_TOP, 0x01FF

        .section .text
        .globl _start
_start:
        bra     reset
leg_id:
        .byte   0xFF            ; at LEG_ID_ADDRESS; the loader patches 0..3 in

reset:
        sei
        lds     #STACK_TOP
        ldx     #REGS
        ; Interrupts reach us through BUFFALO's RAM jump table.
        ldaa    #JMP_EXT
        staa    *PV_TOC1
        staa    *PV_TOC5
        staa    *PV_ILLOP
        staa    *PV_COP
        staa    *PV_CLM
        ldd     #oc1_isr
        std     *PV_TOC1+1
        ldd     #oc5_isr
        std     *PV_TOC5+1
        ; A COP reset, an illegal opcode or a clock-monitor fail restarts us cleanly.
        ldd     #reset
        std     *PV_ILLOP+1
        std     *PV_COP+1
        std     *PV_CLM+1
        ; A board without a valid id cannot know which way its servos face:
        ; drive none of them and only keep the COP quiet.
        ldaa    leg_id
        cmpa    #3
        bhi     halt
        tab
        andb    #1
        stab    *right          ; odd ids are right legs
        inca                    ; bit 1 of id + 1 is bit 0 XOR bit 1 of the id
        lsra
        anda    #1
        staa    *home
        staa    *phase
        ; Port C inputs, simple strobed mode, STRA falling edge, no interrupt.
        clr     DDRC,x
        clr     PIOC,x
        ldaa    PIOC,x          ; PIOC then PORTCL clears a stale STAF
        ldaa    PORTCL,x
        clr     PORTB,x
        ; Stand still at the STOP pose until told otherwise.
        clra
        staa    *cmd
        staa    *running
        staa    *silent
        staa    *pend_pb
        ldd     stand
        std     *cur
        ldaa    stand+2
        staa    *cur+2
        ; OC1 raises PA6..PA4 at each frame start; OC2..OC4 drop them.
        ldaa    #JOINT_PIN_MASK
        staa    OC1M,x
        staa    OC1D,x
        ldaa    #TCTL1_CLEAR_234
        staa    TCTL1,x
        ldd     TCNT,x
        addd    #100            ; first frame starts 50 us from now
        std     TOC1,x
        addd    #HALF_FRAME_CYCLES
        std     TOC5,x
        ldaa    #0xF8           ; clear stale output-compare flags
        staa    TFLG1,x
        ldaa    #OC1F|OC5F
        staa    TMSK1,x
        cli

; Sleep until an interrupt and feed the COP (every 10 ms at most thanks to OC5):
; if an interrupt handler ever hangs, the COP resets the board.
main:
        wai
        bsr     cop
        bra     main

; No valid leg id: keep every servo pin low (whatever ran before) and idle.
halt:
        clr     OC1M,x
        clr     TCTL1,x
        clr     PORTB,x
1:      bsr     cop
        bra     1b

        .include "cop.inc"

; ---- one frame of work: strobe, watchdog, interpolation, pulse widths ------
; Called with X = REGS; changes X and Y.
prepare:
        ldaa    PIOC,x
        bpl     no_strobe       ; STAF (bit 7) clear: nothing latched
        ldab    PORTCL,x        ; reading PORTCL after PIOC clears STAF
        andb    #PIN_COMMAND_MASK
        clr     silent
        cmpb    #INVALID
        bne     begin
        clrb                    ; code 3 acts as STOP
        bra     begin
no_strobe:
        inc     silent          ; (it may wrap: only a walking leg can trip, and
        ldaa    *silent         ; a strobe that starts it walking clears the count)
        cmpa    #WATCHDOG_FRAMES
        blo     step
        tst     cmd            ; a leg left walking with no strobe for 1 s stops
        beq     step
        clrb
; take up code B (0..2): STOP resets the phase bit, a swing reads and toggles it
begin:
        stab    *cmd
        aslb                    ; B = 2 * code
        beq     1f
        orab    *phase          ; a swing: B = 2 * code + the bit it is picked by
        ldaa    *phase
        eora    #1
        bra     2f
1:      ldaa    *home           ; STOP: back to the start phase
2:      staa    *phase
        ldx     #strokes        ; strokes[B] is the distance from itself to the stroke
        abx
        ldab    0,x
        abx
        stx     *kf
        bsr     keyframe
        ldaa    #1
        staa    *running

step:
        clr     pend_pb
        tst     running
        beq     widths
        inc     pend_pb        ; this frame's pulses belong to the stroke
        inc     kframe
        clr     joint
next_joint:
        ldab    *joint
        ldx     #start
        abx
        ldy     *kf
        aby
        clr     down
        ldaa    1,y             ; target of this joint
        suba    0,x             ; minus start, modulo 256 (C = target below start)
        bcc     1f
        nega                    ; |target - start| < 256
        inc     down
1:      ldab    *kframe
        mul                     ; D = |delta| * k  (<= 250 * 255)
        pshx
        ldx     *nframes
        idiv                    ; X = |delta| * k / n
        xgdx                    ; B = quotient
        pulx
        tst     down
        beq     2f
        negb                    ; moving down: start - quotient
2:      addb    0,x             ; B = start +- quotient
        ; joint limits, in the firmware whatever the tables say
        pshx
        tba
        ldab    *joint
        aslb
        ldx     #limits
        abx
        cmpa    0,x
        bhs     3f
        ldaa    0,x
3:      cmpa    1,x
        bls     4f
        ldaa    1,x
4:      pulx
        staa    3,x             ; cur[joint] (cur follows start)
        inc     joint
        ldab    *joint
        cmpb    #3
        blo     next_joint
        ; keyframe finished: move on, and stop running after the last one
        ldx     *kf
        ldaa    *kframe
        cmpa    0,x
        blo     widths
        ldab    #4
        abx
        stx     *kf
        bsr     keyframe
        tst     nframes+1
        bne     widths
        clr     running

; The pins fall at TOC2..TOC4 = frame start + 2000 + 8 * position, mirrored on a right leg
; (written here, at the frame start, long after the last frame's pulses ended).
widths:
        ldx     #cur
        ldy     #REGS+TOC2
5:      clra
        ldab    0,x
        tst     right
        beq     6f
        negb
        addb    #POSITION_MAX
6:      lsld
        lsld
        lsld
        addd    #PULSE_MIN_CYCLES
        addd    REGS+TOC1       ; this frame's start
        std     0,y
        inx
        iny
        iny
        cpx     #cur+3
        blo     5b
        rts

; start a keyframe at *kf from the current positions
keyframe:
        ldd     *cur
        std     *start
        ldaa    *cur+2
        staa    *start+2
        clr     kframe
        ldx     *kf
        ldab    0,x
        clra
        std     *nframes
        rts

; ---- interrupts -------------------------------------------------------------
; Frame start: the pins just went high. Prepare this frame (it schedules the falls).
oc1_isr:
        ldx     #REGS
        ldaa    #OC1F           ; write-one-to-clear only OC1F (no BCLR here)
        staa    TFLG1,x
        bsr     prepare
        ldx     #REGS
        ldd     TOC1,x
        addd    #HALF_FRAME_CYCLES
        std     TOC5,x
        ldd     TOC1,x
        addd    #FRAME_CYCLES
        std     TOC1,x
        ldaa    *pend_pb
        staa    PORTB,x
        rti

; Half frame: only wakes the main loop so the COP is fed every 10 ms.
oc5_isr:
        ldaa    #OC5F
        staa    REGS+TFLG1
        rti

; ---- tables (left-leg frame) ------------------------------------------------
; keyframe: frames, hip, shoulder, knee; a 0-frame entry ends the stroke.
; `strokes`, the stroke tables and `stand` (STOP's target) are generated from
; dogbot/legtables.py: rebuild with `python -m dogbot.flash.build`.
        .include "keyframes.inc"
limits:
        .byte   60, 190         ; hip low, high
        .byte   90, 180         ; shoulder
        .byte   80, 200         ; knee
