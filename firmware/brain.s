; brain.s -- dogbot brain firmware for a fifth MC68HC11E9 (8 MHz crystal, E = 2 MHz).
;
; Runs from the EEPROM at $B600 (BUFFALO jumps here at reset when PE0 is high)
; and does what the host does over the parallel port: read the six touch
; sensors, run the evolved program, play the chosen behaviour's gait phases to
; the four leg boards, and end an episode on the paper's dead rule, on the step
; limit or on a press of the start button.
;
; The program and the gait tables are not written here: dogbot appends them at
; the label `data` (see dogbot/brain/image.py, which generates them from
; dogbot/hardware/gaits.py and the program file). Layout (offsets D_*):
;   max_steps (word), dead_repeats (word), kind (0 strict, 1 loose),
;   5 gait records (FORW BACK LEFT RIGHT STOP) of GAIT_PHASES phases, each the
;   command word and its BUSY-fall timeout in ticks (the legs' phase bits make
;   the same word an air or a ground stroke), then the program:
;   strict: the 64-entry table, 2 bits per action, 4 readings a byte, LSB first;
;   loose: HC11 code compiled from the tree by dogbot/brain/compile.py, entered
;   with a JMP and returning the action in B (its deviate actions count their
;   visits in RAM at TURNS, cleared at every episode start).
;
; Wiring (firmware/PROTOCOL.md): PORTB = leg command word, STRB (simple strobed
; mode, active high: its falling edge, two E cycles after the write, is the
; edge the legs latch on) to the four STRA inputs; PA0 = BUSY; PA1 = start
; button (pressed = low); PA6 = status LED; PC5..PC0 = TS4 TS3 TS2 TS1 SR SL
; (touched = low), DDRC = 0.
;
; Every end and every fault goes through `restart`: it writes and strobes the
; all-STOP word, then idles with the reason blinking on the LED until the
; button starts the next episode: the reason's number of blinks (160 ms on,
; 160 ms off), repeated every 5.12 s. A 10 ms OC1 tick times the BUSY waits (a
; timeout abandons the wait for `restart`), feeds the COP only during those
; guarded waits and drives the LED; everywhere else the main line feeds the
; COP itself, so a hang there ends in a COP reset. The button is read at the
; start of every step: hold it until the LED goes out to end an episode.
; Before a cycle whose behaviour differs from the last one's the brain strobes
; one all-STOP phase (the STOP record's first), so that every leg's phase bit is
; back at its start phase even if a strobe was lost (firmware/PROTOCOL.md).
; Numbers below must equal dogbot/hardware/protocol.py (tests/firmware/test_equates.py).

; ---- protocol constants (mirrored in dogbot/hardware/protocol.py) ----------
        .equ ALL_STOP,          0x00
        .equ EEPROM_BASE,       0xB600
        .equ REGS,              0x1000
        .equ BRAIN_PIN_BUSY,    0x01            ; PA0
        .equ BRAIN_PIN_BUTTON,  0x02            ; PA1
        .equ BRAIN_PIN_LED,     0x40            ; PA6
        .equ BRAIN_SENSOR_MASK, 0x3F            ; PC5..PC0
        .equ BRAIN_PIOC,        0x01            ; INVB: STRB active high, simple strobed mode
        .equ BRAIN_TICK_CYCLES, 20000           ; 10 ms
        .equ BRAIN_RISE_TICKS,  5               ; BUSY_RISE_S (40 ms) in ticks, +1 for the partial first tick
        .equ BRAIN_BLINK_SHIFT, 4               ; one LED blink phase = 2^4 ticks (160 ms) ...
        .equ BRAIN_BLINK_PHASES, 32             ; ... and a code repeats every 32 phases
        .equ END_TIME,          1
        .equ END_DEAD,          2
        .equ END_BUTTON,        3
        .equ FAULT_NO_BUSY,     4
        .equ FAULT_BUSY_STUCK,  5
        .equ FAULT_COP,         6
        .equ FAULT_ILLEGAL,     7
        .equ FAULT_CLOCK,       8
        .equ ACTION_IDLE,       4               ; STOP: FORW BACK LEFT RIGHT are 0..3
        .equ D_MAX_STEPS,       0
        .equ D_DEAD_REPEATS,    2
        .equ D_KIND,            4
        .equ D_GAITS,           5
        .equ GAIT_PHASES,       2
        .equ GAIT_RECORD,       4
        .equ D_PROGRAM,         25
        .equ TURNS,             0x40            ; visit counts of a loose program's deviate actions
        .equ TURNS_SIZE,        0x84            ; up to BUFFALO's jump table at $00C4

; ---- on-chip registers (offsets from REGS, used as n,x) ---------------------
        .equ PORTA,  0x00
        .equ PIOC,   0x02
        .equ PORTC,  0x03
        .equ PORTB,  0x04
        .equ DDRC,   0x07
        .equ OC1M,   0x0C
        .equ TCNT,   0x0E
        .equ TOC1,   0x16
        .equ TCTL1,  0x20
        .equ TMSK1,  0x22
        .equ TFLG1,  0x23
        .equ COPRST, 0x103A
        .equ OC1F,   0x80

; ---- BUFFALO's RAM jump table: the ROM vectors point here -------------------
        .equ PV_TOC1,  0x00DF
        .equ PV_ILLOP, 0x00F7
        .equ PV_COP,   0x00FA
        .equ PV_CLM,   0x00FD
        .equ JMP_EXT,  0x7E

; ---- RAM variables (page 0) -------------------------------------------------
        .equ reason,  0x00      ; why the last episode ended (0: none yet) ...
        .equ mode,    0x01      ; ... and 1 while an episode runs (one word)
        .equ guard,   0x03      ; fault code of the current BUSY wait (0: none) ...
        .equ timeout, 0x04      ; ... and its ticks left (one word: set atomically)
        .equ ticks,   0x06      ; word: free-running tick count (LED blinking)
        .equ reading, 0x08      ; the sensors, bit i = SENSORS[i] touched
        .equ prev,    0x09      ; the last action (0..4), $FF before the first
        .equ run,     0x0A      ; word: how many times in a row `prev` was chosen
        .equ steps,   0x0C      ; word: steps taken
        .equ phases,  0x14      ; gait phases left
        .equ STACK_TOP, 0x01FF

        .section .text
        .globl _start
_start:
        bra     reset
; Every reset path is an entry: BUFFALO (PE0 high) and the three pseudo-vectors.
cop_entry:
        ldab    #FAULT_COP
        bra     restart
illop_entry:
        ldab    #FAULT_ILLEGAL
        bra     restart
clock_entry:
        ldab    #FAULT_CLOCK
        bra     restart
reset:
        clrb
; B = the reason shown on the LED (0: none)
restart:
        sei
        lds     #STACK_TOP
        ldx     #REGS
        ; the legs first: all-STOP, strobed by the PORTB write
        ldaa    #BRAIN_PIOC
        staa    PIOC,x
        stab    *reason
        clra
        staa    PORTB,x
        staa    DDRC,x
        staa    *mode
        staa    *guard
        ; every reset and interrupt reaches us through BUFFALO's RAM jump table
        ldaa    #JMP_EXT
        staa    *PV_TOC1
        staa    *PV_ILLOP
        staa    *PV_COP
        staa    *PV_CLM
        ldd     #tick_isr
        std     *PV_TOC1+1
        ldd     #illop_entry
        std     *PV_ILLOP+1
        ldd     #cop_entry
        std     *PV_COP+1
        ldd     #clock_entry
        std     *PV_CLM+1
        ldd     TCNT,x
        addd    #BRAIN_TICK_CYCLES
        std     TOC1,x
        ldaa    #OC1F
        staa    TFLG1,x
        staa    TMSK1,x
        cli
idle:
        bsr     released        ; a button still held from the last episode
1:      wai                     ; the tick wakes us every 10 ms
        bsr     cop
        brset   PORTA,x,#BRAIN_PIN_BUTTON,1b   ; a press pulls the line low
        bsr     released        ; start when it is let go

; ---- one episode --------------------------------------------------------------
        ldd     #0x0001
        std     *reason         ; reason = 0, mode = 1
        clrb
        std     *steps
        std     *run
        decb
        stab    *prev
        ldy     #TURNS          ; every deviate action fires on its first visit
1:      clr     0,y
        iny
        cpy     #TURNS+TURNS_SIZE
        blo     1b
next_step:
        bsr     cop
        ldd     *steps          ; the step limit first: a run that is over ends by time
        cpd     data+D_MAX_STEPS
        ldab    #END_TIME
        bhs     finish
        ldab    #END_BUTTON
        brclr   PORTA,x,#BRAIN_PIN_BUTTON,finish ; held down at a step's start
        ldaa    PORTC,x         ; touched pulls its line low
        coma
        anda    #BRAIN_SENSOR_MASK
        staa    *reading
        bsr     think           ; B = action 0..4
        ldaa    *prev
        stab    *prev
        cba
        beq     2f              ; the same behaviour again: the dead rule counts on
        ; A change of behaviour: the legs to their start phases first, unless the
        ; last cycle left them there (STOP, or none yet: $FF) or this one is STOP.
        ldx     #REGS
        cmpa    #ACTION_IDLE
        bhs     1f
        cmpb    #ACTION_IDLE
        beq     1f
        ldy     #data+D_GAITS+ACTION_IDLE*GAIT_RECORD
        ldaa    #1              ; the STOP record's first phase: all-STOP
        bsr     playing
1:      ldx     #0
        stx     *run
2:      ldx     *run
        inx
        stx     *run
        ldx     *steps
        inx
        stx     *steps
        ldx     #REGS
        bsr     play
        ldd     *run
        cpd     data+D_DEAD_REPEATS
        bls     next_step
        ldab    #END_DEAD
finish:
        bra     restart

released:
        wai
        bsr     cop
        brclr   PORTA,x,#BRAIN_PIN_BUTTON,released
        rts

        .include "cop.inc"

; ---- the gait: every phase strobed, then BUSY up, then BUSY down ----------
play:
        ldab    *prev
        ldaa    #GAIT_RECORD
        mul
        addd    #data+D_GAITS
        xgdy
        ldaa    #GAIT_PHASES
playing:                        ; Y = a gait record, A = how many of its phases
        staa    *phases
phase:
        bsr     cop             ; a tick between two waits finds no guard: feed it here
        ldaa    0,y
        staa    PORTB,x         ; STRB pulses: the legs latch on its falling edge
        ldd     #FAULT_NO_BUSY*256+BRAIN_RISE_TICKS
        std     *guard
3:      brclr   PORTA,x,#BRAIN_PIN_BUSY,3b     ; the legs start at their next frame
        ldaa    #FAULT_BUSY_STUCK
        ldab    1,y
        std     *guard
4:      brset   PORTA,x,#BRAIN_PIN_BUSY,4b
        clr     guard
        iny
        iny
        dec     phases
        bne     phase
        rts

; ---- the program: B = action 0..4 for `reading` ------------------------------
think:
        ldab    data+D_KIND
        bne     loose
        ldx     #data+D_PROGRAM ; strict: 2 bits per reading, 4 readings a byte
        ldab    *reading
        lsrb
        lsrb
        abx
        ldaa    0,x
        ldab    *reading
        andb    #3
        beq     6f
5:      lsra
        lsra
        decb
        bne     5b
6:      tab
        andb    #3
        rts
loose:                          ; a loose program is HC11 code compiled by dogbot
        jmp     data+D_PROGRAM  ; (dogbot/brain/compile.py); it returns B itself

; ---- the 10 ms tick -----------------------------------------------------------
tick_isr:
        ldx     *ticks
        inx
        stx     *ticks
        ldx     #REGS
        ldaa    #OC1F
        staa    TFLG1,x
        ldd     TOC1,x
        addd    #BRAIN_TICK_CYCLES
        std     TOC1,x
        tst     guard
        beq     led
        bsr     cop             ; a guarded wait: it ends by BUSY or by its timeout
        dec     timeout
        bne     led
        ldab    *guard          ; timed out: abandon the wait
        jmp     restart
led:
        tst     mode
        bne     led_on
        ldd     *ticks          ; blink phase p: on while p < 2 * reason and p even
        lsrd
        lsrd
        lsrd
        lsrd
        andb    #BRAIN_BLINK_PHASES-1
        ldaa    *reason
        asla
        cba
        bls     led_off
        lsrb
        bcs     led_off
led_on:
        bset    PORTA,x,#BRAIN_PIN_LED
        rti
led_off:
        bclr    PORTA,x,#BRAIN_PIN_LED
        rti

; ---- dogbot appends the gait tables and the program here -----------------------
data:
