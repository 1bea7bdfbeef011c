; Feed the COP watchdog: the 68HC11's arming sequence, $55 then $AA to COPRST
; (each program defines COPRST). Shared by legs.s and brain.s.
cop:
        ldaa    #0x55
        staa    COPRST
        ldaa    #0xAA
        staa    COPRST
        rts
