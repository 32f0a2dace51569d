# Replay tests: scenario-gen writes a log + truth from the physical model, compass-sim replays
# it through the firmware with serial commands, replay_case.py checks the wire and the
# attitude at static holds. Limits are the acceptance numbers of issues 2 and 3.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(SCN ${CMAKE_CURRENT_SOURCE_DIR}/scenarios)
set(SCN_SHARED ${CMAKE_SOURCE_DIR}/host-sim/scenarios)

function(replay_test name)
    add_test(NAME ${name}
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/replay_case.py
                --sim $<TARGET_FILE:compass-sim> --gen $<TARGET_FILE:scenario-gen> ${ARGN})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()

# Issue 2: perfect sensors, 20 nT / 0.2 mg noise: hold means within 0.03 deg heading,
# 0.015 deg pitch/roll, level and at pitch/roll to ±60.
replay_test(replay_accuracy_grid --scenario ${SCN}/accuracy_grid.scn --max-heading 0.03 --max-tilt 0.015)

# The 24 mountings (sx, sy perpendicular), in index order (docs/protocol.md).
set(MOUNTS "")
foreach(sx +X -X +Y -Y +Z -Z)
    foreach(sy +X -X +Y -Y +Z -Z)
        string(SUBSTRING ${sx} 1 1 ax)
        string(SUBSTRING ${sy} 1 1 ay)
        if(NOT ax STREQUAL ay)
            list(APPEND MOUNTS "${sx},${sy}")
        endif()
    endforeach()
endforeach()

# Issue 2: all 24 mountings, output in the carrier frame, hold means from 0.5 s after each
# eased move stops. (Issue 13 had to skip 1 s: its estimator kept the end of the move in
# the window, 0.032° in one mounting at 0.5 s; the CUSUM restart of issue 10 leaves
# 0.021° heading / 0.009° tilt at worst over the 24.)
set(index 0)
foreach(mount ${MOUNTS})
    replay_test(replay_mount_${index} --scenario ${SCN}/mount_check.scn --set mount=${mount}
        --cmd "$PMCL,SET,MOUNT,${mount}" --max-heading 0.03 --max-tilt 0.015)
    math(EXPR index "${index} + 1")
endforeach()

# Issue 2: factory errors (gains ±5 %, offsets ±2 µT / ±30 mg, non-orthogonality ±1°),
# corrected with the true parameters uploaded through FACTORY,SET.
replay_test(replay_factory_errors --scenario ${SCN_SHARED}/factory_errors.scn
    --cmd "$PMCL,FACTORY,UNLOCK,MCL601"
    --cmd "$PMCL,FACTORY,SET,MAG_GAIN,1.05,0.95,1.02"
    --cmd "$PMCL,FACTORY,SET,MAG_OFFSET,2.0,-2.0,1.0"
    --cmd "$PMCL,FACTORY,SET,MAG_NONORTH,1.0,-0.5,0.8"
    --cmd "$PMCL,FACTORY,SET,MAG_ALIGN,0.5,-0.3,1.2"
    --cmd "$PMCL,FACTORY,SET,ACC_GAIN,0.98,1.03,1.01"
    --cmd "$PMCL,FACTORY,SET,ACC_OFFSET,0.01,-0.02,0.015"
    --cmd "$PMCL,FACTORY,SET,ACC_NONORTH,0.3,-0.4,0.2"
    --max-heading 0.03 --max-tilt 0.015)
# ... and without the factory correction the same log is measurably wrong (the test above
# is not passing by accident).
# The run must pass every other check (wire, ACKs) and be wrong by at least 3° (measured 6.9°; corrected 0.03°) (not
# WILL_FAIL on the whole script, which a crash would pass).
replay_test(replay_factory_errors_uncorrected_fails --scenario ${SCN_SHARED}/factory_errors.scn --min-heading 3.0)

# Issue 3: on-site calibration through the serial commands, solved on the device.
# SPACE_POINTS with 12 attitudes, seed-like interference (~12° before): ≤ 0.1° level and
# tilted to ±60°.
set(SPACE ${SCN}/space12_eval.scn)
replay_test(replay_cal_space_points --scenario ${SPACE} --session SPACE_POINTS:0:12 --eval-from 12
    --max-heading 0.1 --max-tilt 0.015)
# Harder cases: hard iron as large as the Earth field, dip 75°, weak 22 µT and strong 65 µT
# fields, an asymmetric (rotated 3°) soft iron that needs the dip-invariant rotation step.
replay_test(replay_cal_hard_iron_earth --scenario ${SPACE} --set hard_iron=35,-25,25
    --session SPACE_POINTS:0:12 --eval-from 12 --max-heading 0.1)
replay_test(replay_cal_dip75 --scenario ${SPACE} --set field=52,75,12
    --session SPACE_POINTS:0:12 --eval-from 12 --max-heading 0.15)
replay_test(replay_cal_weak_field_22 --scenario ${SPACE} --set field=22,-30,-10
    --session SPACE_POINTS:0:12 --eval-from 12 --max-heading 0.1)
replay_test(replay_cal_strong_field_65 --scenario ${SPACE} --set field=65,70,5
    --session SPACE_POINTS:0:12 --eval-from 12 --max-heading 0.15)
replay_test(replay_cal_rotated_soft_iron --scenario ${SPACE}
    --set soft_iron=1.08,0.06,0.01,-0.04,0.93,0.05,0.02,-0.03,1.02
    --session SPACE_POINTS:0:12 --eval-from 12 --max-heading 0.1)
# Degenerate inputs are refused with their reason and the old calibration stays active:
# a good calibration, then an all-level point set (COPLANAR), then accuracy still holds.
replay_test(replay_cal_coplanar_keeps_old --scenario ${SPACE}
    --session SPACE_POINTS:0:12 --session SPACE_POINTS:12:12:FAIL-COPLANAR --eval-from 24
    --max-heading 0.1)
replay_test(replay_cal_too_few_points --scenario ${SPACE} --session SPACE_POINTS:0:11:FAIL-TOO_FEW_POINTS)
# SPACE_ROTATION: continuous tumbling, and the same by hand with tremor and 30 mg of
# linear acceleration.
replay_test(replay_cal_space_rotation --scenario ${SCN}/rotation_eval.scn --session SPACE_ROTATION:0:2
    --eval-from 2 --max-heading 0.1 --expect-reply "$PMCL,CAL,PROGRESS,")
replay_test(replay_cal_space_rotation_handheld --scenario ${SCN}/handheld_rotation.scn
    --session SPACE_ROTATION:0:2 --eval-from 2 --max-heading 0.2)

# Plane modes (level only): PLANE_CIRCLE ≤ 0.3° at level, ended by END or by itself after
# the full turn; refused when tilted, too fast or incomplete. PLANE_POINTS with and without
# reference headings (the deviation curve A..E).
replay_test(replay_cal_plane_circle --scenario ${SCN_SHARED}/plane_circle.scn --session PLANE_CIRCLE:0:2
    --eval-from 2 --max-heading 0.3)
replay_test(replay_cal_plane_circle_auto_end --scenario ${SCN}/plane_circle_overshoot.scn
    --session PLANE_CIRCLE:0:2:auto --eval-from 2 --max-heading 0.3)
replay_test(replay_cal_plane_circle_incomplete --scenario ${SCN_SHARED}/plane_circle.scn
    --session PLANE_CIRCLE:0:1:FAIL-INCOMPLETE_TURN)
replay_test(replay_cal_plane_circle_tilted --scenario ${SCN}/plane_circle_tilted.scn
    --session PLANE_CIRCLE:0:2:FAIL-NOT_LEVEL)
replay_test(replay_cal_plane_circle_too_fast --scenario ${SCN}/plane_circle_fast.scn
    --session PLANE_CIRCLE:0:2:FAIL-TOO_FAST)
replay_test(replay_cal_plane_points --scenario ${SCN}/plane_points_eval.scn --session PLANE_POINTS:0:8
    --eval-from 8 --max-heading 0.3)
# With reference bearings the constant mounting (lubber-line) offset is removed too: the
# bearings are 2.5° off the compass's own X axis and the output follows the bearings...
# The curve's constant measures the rotation about the vertical: nothing of the figure is
# assumed (the LEVEL_ONLY RESULT's last field, issue 10 part 2).
replay_test(replay_cal_plane_points_reference --scenario ${SCN}/plane_points_eval.scn
    --session PLANE_POINTS:0:8:ref --ref-offset 2.5 --eval-from 8 --max-heading 0.05
    --expect-reply ",LEVEL_ONLY,0.00*")
# ... which no field-only calibration can do.
replay_test(replay_cal_plane_points_offset_needs_reference --scenario ${SCN}/plane_points_eval.scn
    --session PLANE_POINTS:0:8 --ref-offset 2.5 --eval-from 8 --min-heading 2.0)
# Plane modes in every one of the 24 mountings (issue 7, defect 1): the disturbance
# reference the session stores must be taken in the frame the main loop judges in, so
# clean data after SAVE is 'N' throughout; heading accuracy as with the identity mount.
# Hard iron (−20, −12, 4) µT.
set(index 0)
foreach(mount ${MOUNTS})
    replay_test(replay_plane_circle_mount_${index} --scenario ${SCN_SHARED}/plane_circle.scn
        --set mount=${mount} --set hard_iron=-20,-12,4 --cmd "$PMCL,SET,MOUNT,${mount}"
        --session PLANE_CIRCLE:0:2 --eval-from 2 --max-heading 0.3 --status-after-save N)
    replay_test(replay_plane_points_mount_${index} --scenario ${SCN}/plane_points_eval.scn
        --set mount=${mount} --set hard_iron=-20,-12,4 --cmd "$PMCL,SET,MOUNT,${mount}"
        --session PLANE_POINTS:0:8 --eval-from 8 --max-heading 0.05 --status-after-save N)
    math(EXPR index "${index} + 1")
endforeach()
replay_test(replay_cal_plane_points_bunched --scenario ${SCN}/plane_points_eval.scn
    --session PLANE_POINTS:0:4:ref:FAIL-POOR_COVERAGE)

# Issue 10 part 4, the rolling deck: a full turn while the deck rolls ±10° (0.15 Hz) and
# pitches ±6° (0.1 Hz), 6 µT of vertical hard iron: ≤ 0.3° level (holds 62-73) and ≤ 0.5°
# at any evaluated attitude within ±10° (holds 2-73); the result says hz, the five vertical
# couplings and the rotation about the vertical were determined. Before: NOT_LEVEL.
set(DECK ${SCN}/plane_deck_roll10.scn)
replay_test(replay_cal_plane_deck_level --scenario ${DECK} --session PLANE_CIRCLE:0:2 --eval-from 62
    --max-heading 0.3 --expect-reply "$PMCL,CAL,TERMS,FIT,5,ROT,")
replay_test(replay_cal_plane_deck_tilted --scenario ${DECK} --session PLANE_CIRCLE:0:2 --eval-from 2
    --max-heading 0.5)
# The same with the soft iron turned 0.5° about the vertical (a level turn leaves that 0.5°):
# the deck's tilts see the rotation too.
replay_test(replay_cal_plane_deck_rotated_iron --scenario ${DECK}
    --set soft_iron=1.04480,0.00953,0.02013,0.02712,0.97012,-0.01482,0.02000,-0.01500,0.98000
    --session PLANE_CIRCLE:0:2 --eval-from 2 --max-heading 0.5 --expect-reply "$PMCL,CAL,TERMS,FIT,5,ROT,")
# ... in every mounting (the deck fit runs in the carrier frame).
replay_test(replay_cal_plane_deck_mount_13 --scenario ${DECK} --set mount=-Y,+Z --cmd "$PMCL,SET,MOUNT,-Y,+Z"
    --session PLANE_CIRCLE:0:2 --eval-from 2 --max-heading 0.5 --status-after-save N)
# ±5° of roll, which calibrated before (0.17° level with the issue's iron; here 1.67° at
# 10° of roll): not worse level, and now right within ±10° too.
replay_test(replay_cal_plane_deck_roll5 --scenario ${SCN}/plane_deck_roll5.scn --session PLANE_CIRCLE:0:2
    --eval-from 2 --max-heading 0.3)
# A level turn cannot see hz: the result says so (ZERO, nothing determined)...
replay_test(replay_cal_plane_level_terms --scenario ${SCN}/plane_level_eval10.scn --session PLANE_CIRCLE:0:2
    --eval-from 62 --max-heading 0.15 --expect-reply "$PMCL,CAL,TERMS,ZERO,0,NOROT,")
# ... and at 10° of roll the unseen 6 µT leave degrees (the test is not passing by accident).
replay_test(replay_cal_plane_level_wrong_tilted --scenario ${SCN}/plane_level_eval10.scn
    --session PLANE_CIRCLE:0:2 --eval-from 2 --min-heading 1.0)
# Surge and sway of ±60 mg make the measured tilt unusable: refused with its own reason.
replay_test(replay_cal_plane_deck_sway --scenario ${SCN}/plane_deck_sway.scn
    --session PLANE_CIRCLE:0:2:FAIL-ACCELERATION --expect-reply "$PMCL,CAL,HINT,")
# The level circle, issue 10's goal: ≤ 0.15°.
# Its figure keeps the allowance for the rotation it cannot see, and says so: the assumed
# part 0.025 × the anisotropy of the seed-like horizontal iron (axes 1.0491 / 0.9659 of
# [[1.045, 0.018], [0.018, 0.97]]: 8.6 %) = 0.12°.
replay_test(replay_cal_plane_circle_goal --scenario ${SCN_SHARED}/plane_circle.scn --session PLANE_CIRCLE:0:2
    --eval-from 2 --max-heading 0.15 --expect-reply ",LEVEL_ONLY,0.12*")

# The command line, malformed logs, --state power cycles and corruption, MOVED.
# Issue 7, defect 2: a missing temperature is never sent as 0.00 °C.
add_test(NAME replay_missing_temperature
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/missing_temp_test.py $<TARGET_FILE:compass-sim>)
add_test(NAME replay_cli_and_state
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_and_state_test.py
            $<TARGET_FILE:compass-sim> $<TARGET_FILE:scenario-gen> ${SCN})

# Real recordings (BROAD, data/real/): undisturbed slow rotation against the optical
# truth, and the attached-magnet trials calibrated with SPACE_ROTATION during the magnet
# phase (applied to that phase in a second, power-cycled run).
add_test(NAME replay_real_broad
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/real_broad_test.py
            $<TARGET_FILE:compass-sim> ${CMAKE_SOURCE_DIR}/data/real ${CMAKE_SOURCE_DIR}/tools)

# Every output sentence (not just hold means) within 0.03° heading / 0.015° pitch and roll
# when the output averages enough noise away: SET,RATE,1 (50 samples an output), or
# SET,FILTER,1.0 at the default 10 Hz (after the filter has settled).
replay_test(replay_static_per_output_1hz --scenario ${SCN}/static_long.scn --cmd "$PMCL,SET,RATE,1"
    --per-output --settle 2 --max-heading 0.03 --max-tilt 0.015)
replay_test(replay_static_per_output_filter --scenario ${SCN}/static_long.scn --cmd "$PMCL,SET,FILTER,1.0"
    --per-output --settle 11 --max-heading 0.03 --max-tilt 0.015)
# Issue 13: with the default estimator, every 10 Hz output 1.5 s into each hold (attitudes to
# ±60°) within 0.03° / 0.015°.
replay_test(replay_static_per_output_default --scenario ${SCN}/static_long.scn
    --per-output --settle 1.5 --max-heading 0.03 --max-tilt 0.015)

# Issue 4: SET,DECL,AUTO against NOAA's official WMM2025 test table, end to end on the wire.
add_test(NAME replay_decl_auto_noaa
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/decl_auto_test.py $<TARGET_FILE:compass-sim>
            ${CMAKE_SOURCE_DIR}/examples/example_seed12.log.csv ${CMAKE_SOURCE_DIR}/data/wmm/WMM2025_TEST_VALUES.txt)

# 12 points with only ±30° of tilt: accepted, with a larger (and predicted) error.
replay_test(replay_cal_space_points_moderate_tilt --scenario ${SCN}/space12_moderate.scn
    --session SPACE_POINTS:0:12 --eval-from 12 --max-heading 0.5)

# A noisy accelerometer (5 mg) still finds its still blocks: the rotation is observed (ROT).
replay_test(replay_cal_space_rotation_noisy_accel --scenario ${SCN}/rotation_eval.scn --set noise=20,5,0.01
    --set soft_iron=1.08,0.06,0.01,-0.04,0.93,0.05,0.02,-0.03,1.02
    --session SPACE_ROTATION:0:2 --eval-from 2 --max-heading 0.3 --expect-reply ",ROT,ALL_ATTITUDES")

# Issue 9: the factory procedure solved on the device (FACTORY,START/POINT/END/SAVE), on a
# board with gains ±5 %, offsets ±3 µT / ±40 mg, non-orthogonality ±1.5°, misalignments ±1°:
# 24 positions on six faces with fixture references, then level and tilted holds against
# the truth; the parameters against the log header within the stated tolerances.
function(factory_test name)
    add_test(NAME ${name}
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/factory_procedure_test.py
                --sim $<TARGET_FILE:compass-sim> --gen $<TARGET_FILE:scenario-gen> ${ARGN})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()
set(FACTORY_SCN ${SCN}/factory_procedure.scn)
set(FACTORY_ACCURACY --level-holds 12 --max-heading-level 0.1 --max-heading-tilted 0.2 --max-tilt 0.05)
factory_test(replay_factory_procedure --scenario ${FACTORY_SCN} --positions 24 --check-params ${FACTORY_ACCURACY})
# No reference angles: the accelerometer → board rotation is unobservable and the result says
# so; on a board whose accelerometer is square to the board everything else still holds ...
factory_test(replay_factory_procedure_no_ref --scenario ${FACTORY_SCN} --positions 24 --no-ref --check-params
    --set "acc_factory=gain,0.962,1.045,1.013,offset,0.035,-0.038,0.022,nonorth_deg,-1.3,1.1,-0.8"
    ${FACTORY_ACCURACY})
# ... and with the ±1° accelerometer misalignment left, pitch and roll are that far off.
factory_test(replay_factory_procedure_no_ref_misaligned --scenario ${FACTORY_SCN} --positions 24 --no-ref
    ${FACTORY_ACCURACY})
set_tests_properties(replay_factory_procedure_no_ref_misaligned PROPERTIES WILL_FAIL TRUE)
# Field unknown to the device (START,BOTH): gains relative, the heading the same.
factory_test(replay_factory_procedure_field_unknown --scenario ${FACTORY_SCN} --positions 24 --start BOTH
    ${FACTORY_ACCURACY})
# A POINT during which the board moves is refused (MOVED) and not counted.
factory_test(replay_factory_point_moved --scenario ${FACTORY_SCN} --positions 24 --moved-hold 5 ${FACTORY_ACCURACY})
# Position sets that do not determine the parameters are refused with the reason.
factory_test(replay_factory_too_few_faces --scenario ${FACTORY_SCN} --positions 16 --expect FAIL-TOO_FEW_FACES)
factory_test(replay_factory_too_few_positions --scenario ${FACTORY_SCN} --positions 11 --expect FAIL-TOO_FEW_POSITIONS)
# Temperature: 24 positions at 25 °C and 8 at 60 °C fit the offset (and gain) drift; in the
# field the board warms 25 → 60 °C and the heading holds ...
factory_test(replay_factory_temperature --scenario ${SCN}/factory_two_temps.scn --positions 32 --rest-hold 24
    --check-params --eval-scenario ${SCN}/field_warmup.scn --max-heading-eval 0.1)
# ... while the same board calibrated at 25 °C only drifts by more than 1°.
factory_test(replay_factory_temperature_without_model --scenario ${SCN}/factory_two_temps.scn --positions 24
    --eval-scenario ${SCN}/field_warmup.scn --min-heading-eval 1.0)
# Issue 11: the fault matrix (spike, frozen magnetometer, ±800 µT saturation, 2 s without
# samples) judged against the generator's truth: implausible samples left out, 'P' with
# empty fields once a fault is detected, output kept going without samples.
add_test(NAME replay_fault_matrix
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix_test.py
            $<TARGET_FILE:compass-sim> $<TARGET_FILE:scenario-gen>)
# Issue 13: THD checks in the spirit of ISO 22090-2 / MSC.116(73), every sentence against the
# truth at its latest sample (thd_case.py), default settings, 20 nT / 0.2 mg at 50 Hz.
function(thd_test name)
    add_test(NAME ${name}
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/thd_case.py
                --sim $<TARGET_FILE:compass-sim> --gen $<TARGET_FILE:scenario-gen> ${ARGN})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()
# Static error on 12 equidistant headings: every sentence 1.5 s into a hold within 0.03°.
thd_test(thd_static_equidistant --scenario ${SCN}/thd_static_headings.scn --static 1.5:0.03 --tilt 0.015)
# Turntable at 10 and 20 °/s: every sentence 1 s into the turn within 0.3°, HCROT within
# 6 deg/min of the truth, settled to 0.1° within 1 s of the stop, at rest within 0.03°;
# HCROT valid (A) except in the first 0.2 s after the motion changes (a new window needs 5
# samples before its rate counts).
foreach(rate 10 20)
    math(EXPR turn_s "360 / ${rate}")
    math(EXPR stop_s "3 + ${turn_s}")
    math(EXPR last_s "2 + ${turn_s}")
    thd_test(thd_turntable_${rate}dps --scenario ${SCN}/thd_turntable.scn --line "turn ${turn_s} ${rate}"
        --line "hold 10 0 0 4" --cmd "$PMCL,SET,OUTPUT,HDG,XDR,ROT"
        --window 4:${last_s}.98:0.3 --tilt 0.015 --rot-window 4:${last_s}.98:6
        --settle ${stop_s}:${stop_s}.99:0.1:1 --static 1.5:0.03
        --expect-rot-status 0.2:2.99:A --expect-rot-status 3.2:${last_s}.98:A --expect-rot-status ${stop_s}.2:100:A)
endforeach()
# 90° heading steps (and back across 0/360): settled to 0.1° within 1 s.
thd_test(thd_step_90 --scenario ${SCN}/thd_step90.scn --settle 4:7.99:0.1:1 --settle 8:12:0.1:1 --static 1.5:0.03)
# 70° S to 70° N: WMM2025 field (F µT, dip, declination) at sea level on 2026-06-01 at
# 70S 170E, 70S 0E, 35S 20E, 0N 30W, 35N 140E, 70N 20E, 70N 60W (docs/benchmarks.md).
# Static within 0.1° after 1.5 s, 10 and 20 °/s turns within 0.3°, settled within 1 s.
set(THD_FIELDS 63.9,-82.42,96.53 37.296,-60.20,-20.84 25.155,-63.94,-28.53 28.066,-22.75,-16.17
               46.408,48.60,-7.65 54.022,78.64,11.89 56.102,82.04,-29.74)
set(THD_PLACES 70S170E 70S000E 35S020E 00N030W 35N140E 70N020E 70N060W)
foreach(field place IN ZIP_LISTS THD_FIELDS THD_PLACES)
    thd_test(thd_latitude_${place} --scenario ${SCN}/thd_latitude.scn --set field=${field}
        --static 1.5:0.1 --window 24:41.99:0.3 --window 43:58.99:0.3 --settle 59:64:0.1:1)
endforeach()
# Issue 10: continuous rotation with no still moment — a 60 s hand tumble (25°/s, ±75°,
# ±20 mg linear acceleration throughout): the rotation step takes every sample's g⊗m
# moments (cal_rotation_acc.h), so the rotated soft iron's 3.7° rotation is recovered (ROT)
# and the result is that of a fit over every sample: ≤ 0.08° level and tilted. Seed-like
# (symmetric) iron on the same motion, and the same tumble shaken by ±150 mg: the tilt is
# unusable, the rotation is refused (NOROT), the magnetic fit still holds.
replay_test(replay_cal_hand_tumble --scenario ${SCN}/hand_tumble.scn --session SPACE_ROTATION:0:2
    --eval-from 2 --max-heading 0.08 --expect-reply ",ROT,ALL_ATTITUDES")
replay_test(replay_cal_hand_tumble_seed_iron --scenario ${SCN}/hand_tumble.scn
    --set soft_iron=1.045,0.018,0.02,0.018,0.97,-0.015,0.02,-0.015,0.98
    --session SPACE_ROTATION:0:2 --eval-from 2 --max-heading 0.08 --expect-reply ",ROT,ALL_ATTITUDES")
replay_test(replay_cal_hand_tumble_shaken --scenario ${SCN}/hand_tumble_shaken.scn
    --set soft_iron=1.045,0.018,0.02,0.018,0.97,-0.015,0.02,-0.015,0.98
    --session SPACE_ROTATION:0:2 --eval-from 2 --max-heading 0.15 --expect-reply ",NOROT,ALL_ATTITUDES")

# Issue 10: the reported heading error is honest — on random cases (iron, field, dip,
# noise: tools/prediction_distribution.py) the measured max error over level and tilted
# sweeps lies within 0.5-1.5x the reported figure (+0.02°). A bounded run of 16 cases
# (the full distribution over 100+ seeds is in docs/benchmarks.md).
add_test(NAME replay_prediction_distribution
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/prediction_distribution.py
            --sim $<TARGET_FILE:compass-sim> --gen $<TARGET_FILE:scenario-gen> --scenarios ${SCN}
            --cases 16 --seed 3 --min-share 0.9)
set_tests_properties(replay_prediction_distribution PROPERTIES TIMEOUT 300)
# The same for PLANE_CIRCLE on a rolling deck (issue 10 parts 2 and 4: ±10° roll, ±6°
# pitch at random 0.1-0.2 Hz, judged within ±10°): 12 cases, seed 3 (9 judged, all inside;
# the 237-case distribution over five seeds, 97.0 % inside, is in docs/benchmarks.md).
add_test(NAME replay_prediction_distribution_deck
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/prediction_distribution.py
            --sim $<TARGET_FILE:compass-sim> --gen $<TARGET_FILE:scenario-gen> --scenarios ${SCN}
            --mode PLANE_DECK --cases 12 --seed 3 --min-share 0.9)
set_tests_properties(replay_prediction_distribution_deck PROPERTIES TIMEOUT 300)
# A calm deck (issue 10 part 2, round six): roll ±2.5°, pitch ±1.25°, judged within the
# turn's own tilt, symmetric iron (no unseen rotation), 24 cases of seed 5. Too little tilt
# to determine hz, which is then held at the roll's estimate (no field expected): the
# figure must carry its error, and no OK may be one SAVE refuses. Before round six, 2 cases
# were measured > 3x their figure and > 1° (2.49° against 0.43°) and one OK (a 99.99°
# figure from a bias correction gone far off) could not be saved; now none.
add_test(NAME replay_prediction_distribution_calm_deck
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/prediction_distribution.py
            --sim $<TARGET_FILE:compass-sim> --gen $<TARGET_FILE:scenario-gen> --scenarios ${SCN}
            --mode PLANE_DECK --iron symmetric --seed 5 --cases 24 --deck-amp 2.5 --deck-pitch-ratio 0.5
            --eval-holds own --judge within --max-under 0)
set_tests_properties(replay_prediction_distribution_calm_deck PROPERTIES TIMEOUT 300)
# One of those turns pinned: its bias correction and the correction's first step both run
# far off, so no figure can be had: refused NUMERICAL. Before: OK with a figure beyond 180°
# that SAVE refused; with the first step's shift but no refusal: OK with 169°. Its hint is
# the calm deck's own: repeating the same calm turn would fail the same way.
replay_test(replay_cal_plane_deck_calm_unbounded --scenario ${SCN}/plane_deck_calm25.scn
    --session PLANE_CIRCLE:0:2:FAIL-NUMERICAL
    --expect-reply "$PMCL,CAL,HINT,deck rolls too little: roll more / turn level / SET DECL AUTO*")
# Another: hz held at the roll's estimate (TERMS ROLL) calibrates it, 0.08° at level. Held
# at 0 it contradicted the start the roll had placed: RESIDUAL_TOO_LARGE (59 %).
replay_test(replay_cal_plane_deck_calm_roll_hz --scenario ${SCN}/plane_deck_calm25_roll.scn
    --session PLANE_CIRCLE:0:2 --eval-from 62 --max-heading 0.3 --expect-reply "$PMCL,CAL,TERMS,ROLL,")

# Issue 10's table, the high-dip case: dip 76°, 0.8 mg of accelerometer offset left after
# the factory correction. The accelerometer dominates here (tilt error × tan dip): the
# twelve static points determine the offset (|g| = 1 g, part 5), CAL,ACC reports it
# (−0.804, 0.601, −0.507 mg for −0.8, 0.6, −0.5), and it is applied with the on-site
# parameters: 0.065° level / 0.143° tilted (before: 0.137° / 0.295°; goal 0.15 / 0.22).
replay_test(replay_cal_dip76_acc_offset --scenario ${SPACE} --set field=52,76,5
    --line "acc_factory offset 0.0008 -0.0006 0.0005" --expect-reply "$PMCL,CAL,ACC,OK,-0.80"
    --session SPACE_POINTS:0:12 --eval-from 12 --max-heading 0.22)

# ... and when the points' gravity never leans along one axis (pitch only, no roll), that
# offset cannot be seen: the magnetic calibration is OK, the accelerometer's is not
# estimated (CAL,ACC,NONE,NARROW) and a zero offset is stored.
replay_test(replay_cal_space_points_acc_narrow --scenario ${SCN}/space12_pitch_only.scn
    --session SPACE_POINTS:0:12 --expect-reply "$PMCL,CAL,ACC,NONE,NARROW")
