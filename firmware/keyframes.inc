; keyframes.inc -- GENERATED from dogbot/legtables.py by `python -m dogbot.flash.build`: do not edit.
; The leg firmware's stroke tables (left-leg frame); layout in dogbot/flash/keyframes.py.
strokes:                        ; by 2 * code + phase bit: distance to the stroke's first keyframe
        .byte   stroke_stop-strokes-0             ; code 0, phase 0: STOP
        .byte   stroke_stop-strokes-1             ; code 0, phase 1: STOP
        .byte   stroke_air_forward-strokes-2      ; code 1, phase 0: AIR_FORWARD
        .byte   stroke_ground_forward-strokes-3   ; code 1, phase 1: GROUND_FORWARD
        .byte   stroke_air_back-strokes-4         ; code 2, phase 0: AIR_BACK
        .byte   stroke_ground_back-strokes-5      ; code 2, phase 1: GROUND_BACK
stroke_stop:
        .byte   10
stand:
        .byte   125, 110, 125
        .byte   0
stroke_air_forward:
        .byte   3, 110, 160, 190
        .byte   5, 168, 160, 190
        .byte   1, 168, 110, 125
        .byte   10, 138, 110, 125
        .byte   0
stroke_ground_forward:
        .byte   19, 168, 110, 125
        .byte   0
stroke_air_back:
        .byte   3, 140, 160, 190
        .byte   5, 82, 160, 190
        .byte   1, 82, 110, 125
        .byte   10, 112, 110, 125
        .byte   0
stroke_ground_back:
        .byte   19, 82, 110, 125
        .byte   0
