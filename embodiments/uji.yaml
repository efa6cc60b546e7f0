# UJI Tombatossals, right arm: Mitsubishi PA10-7C, JR3 wrist force-torque sensor, three-finger
# Barrett BH8-282 hand with fingertip tactile sensors. The paper's main platform (Sec. 4, Table 3).
name: uji
summary: Tombatossals right arm, 7-DOF PA10-7C, JR3 wrist F/T, three-finger hand with fingertip tactile pads
model: {urdf: models/uji.urdf}
lowering_hook: uji   # mpc/lower/hooks/uji.py: grasp controller and preshape by object (Sec. 6)
task_frame: {base_position: [0.2, -0.05, 0.0], base_orientation: [0, 0, 90]}
# reachable with the tool pointing down (checked by IK over a 7x8x6 grid of the box)
workspace: {min: [-0.1, 0.4, 0.0], max: [0.5, 0.75, 0.45]}
arm:
  joints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
  flange: flange
  tool: tool
  home: [0.0, 0.16, 0.0, 1.705, 0.0, 1.278, -1.5708]   # tool at (0.2, 0.5, 0.35) pointing down, x along task x
  max_joint_velocity: [3.49, 3.49, 4.54, 6.28, 6.28, 7.85, 7.85]
sensors:
  wrist_ft: {joint: ft_sensor_joint}
  # the fingertip pads cover the distal links' inner faces and wrap their ends (uji.urdf: the
  # links' last 3 mm); the hand's firmware stops a closing finger on a pad's force across the
  # hand, so the support under a fingertip's end does not stop it (three_finger.py stop_forces)
  tactile: {pads: [finger1_tip, finger2_tip, finger3_tip]}
  joint_encoders: {}
# --- lowering: the controller catalogue, the mapping of Table 3, and the event detectors ---
controllers:
  # Thresholds from the hand's geometry and physics (each derived in the comments below; docs/notes-uji.md describes the hand's model):
  # hand 1.055 kg (palm 0.59), pads mu 1.2 x objects' 0.8 = 0.96 (pybullet multiplies), the
  # pregrasp opening w = object width + 2 x 0.02 (0.08-0.14 m for the shipped objects).
  robust_grasp:   # Fig. 4: alignment (Eq. 1), sliding grasp (Eq. 2), force adaptation
    implementation: robust_grasp
    requires: [arm, hand, wrist_ft, tactile]
    # vz 0.06 m/s (Eq. 1's approach): the stop keeps the force within twice fz_threshold on the
    #   pads' 1000 N/m (2 N more: 2 mm). The control runs at 120 Hz, so a contact is seen after
    #   the JR3's 15 Hz filter (10.6 ms) plus one period (8.3 ms); then the hand brakes at
    #   brake_accel: 0.0189 v + v^2 / (2 x 3.8) <= 0.002 m gives v <= 0.071 m/s; 0.06 keeps a
    #   margin of 1.18 (branch gerr measured peak filtered Fz 3.6-7.9 N at 0.08 m/s braking
    #   at 4 m/s^2 with 240 Hz control, against 3.5-6.6 N at 0.03 m/s, 60 Hz, 1 m/s^2).
    # brake_accel 3.8 m/s^2: the brake's inertia (1.055 kg x 3.8 = 4 N) stays within twice
    #   fz_threshold; it pulls on the sensor (reads as less contact), so a touch is kept while
    #   the hand stops and the contact is judged on the still hand (robust_approach.HOLD_S).
    # slide_vz 0.03 m/s: Eq. 2's v_z and the levelling turn, which press the support while the
    #   fingers close (a sustained contact, not a stop): at 120 Hz control the filter and one
    #   period delay a reaction 18.9 ms, 0.0189 s x v + v^2 / 2 <= 2 mm at the ramp's 1 m/s^2
    #   gives 0.047, 0.03 keeps a margin of 1.6 (a stiff mesh top at 0.04 read 8 N).
    # control_rate 120 Hz: half the F/T's 240 Hz rate; 240 Hz would allow 0.079 m/s but costs
    #   about 0.24 ms of CPU per control tick (117 against 74 ms per simulated second), 120 Hz
    #   half of that, which the shorter grasps pay back (bench/campaign.py).
    # fz_threshold 2 N: twice the hand's inertia at the ramp's 1 m/s^2 (1.06 N), well under
    #   what moves a 0.1 kg object pressed from the top.
    # torque_threshold 0.05 N m = fz_threshold x 0.025 m: a contact point over 2.5 cm off the
    #   axis is off-centre; three fingertips landing on the table put it at most w/6 <= 2.3 cm
    #   off, a fingertip on the object's top at w/2 >= 4 cm.
    # retreat 0.03 m: clears the contact depth (the stop's 2 mm at vz plus 2 mm compliance)
    #   seven times before the hand moves sideways, and the fingers' swing as they reopen.
    # grip_force 10 N per pad: two opposing sides hold 2 x 0.96 x 10 / (9.81 + 1) = 1.8 kg at a
    #   1 m/s^2 lift, F3's 2 x 10 N stays within the BH8-282's 20 N fingertip force.
    # hold_fraction 0.5: stable when every side of the grip feels >= 5 N (Hand.holds): two sides
    #   hold 2 x 0.96 x 5 / 10.81 = 0.89 kg (the shipped objects weigh <= 0.2 kg). A fingertip
    #   pad's normal force is at least 1 / (1 + mu) = 0.51 of its finger's command (friction
    #   along the face takes the rest), so a side under half a finger's command is a finger
    #   missing or pressing with an unsensed part (F3 against one lone finger).
    #   Force adaptation first raises the squeeze once to hand.max_force (20 N, the BH8-282's
    #   fingertip force) and checks again: a finger may press partly with its link beside the pad.
    # stability also needs the pads' force vectors (tool frame) to squeeze across the hand with
    #   hold_fraction x grip_force along the axis between the sides (Hand.squeezes): a pad
    #   that presses a flat object's top reads along the approach and adds nothing.
    # stability is judged twice: at the support, then after a 1.5 cm test lift off it (the
    #   support's reaction adds to the pads' forces while the fingertips press the object into
    #   it; robust_grasp.py TEST_LIFT, LIFT_SETTLE: about 0.35 s of simulated time a grasp).
    # regrasp_shape pinch_grasp: a grasp whose pads press but do not squeeze across reopens and
    #   closes again with the distal links at the preshape's angle (the pads stay facing each
    #   other over the close instead of curling over a flat object's top); it takes a retry.
    # max_corrections 2, max_retries 3: one retry for each way a close can miss (a finger
    #   lost: shift towards the pads' object; a close on nothing: move over the contact located,
    #   or, with none located, the search across the closing axis) and one more for the
    #   re-grasp turned a quarter turn. Time: 2.8 s to preshape (0.8 s) and reach the object
    #   (<= 11.7 cm at vz), 1.5 s a correction (3 cm back, <= w/4 sideways, 3 cm forward at
    #   vz), 3 s to close and adapt, 4.5 s a retry (back off the Eq. 2 advance too, reopen,
    #   approach, close): one correction and two retries end in 16.3 s, within a campaign
    #   trial's 20 s; the third retry fits only without a correction. A retry after a lost
    #   finger or a close on nothing backs off to the pre-grasp height instead (the object
    #   stands beside the fingers, robust_approach._reposition(clear=True)): up to 20 cm at the
    #   ramp's speed, 1.1 s, then down again at vz, 2.5 s for 15 cm: 5-6 s a retry, so after
    #   one correction about two retries fit in 20 s.
    defaults: {hand_shape: cylindrical, vx: 0.02, vz: 0.06, slide_vz: 0.03, brake_accel: 3.8,
               torque_threshold: 0.05,
               fz_threshold: 2.0, contact_force: 1.0, grip_force: 10.0, max_approach: 0.30,
               close_speed: 0.8, settle_time: 0.5, max_retries: 3, retreat: 0.03, accel: 1.0,
               max_corrections: 2, hold_fraction: 0.5, control_rate: 120,
               preshape_min_s: 0.3, preshape_max_s: 2.5, preshape_still_speed: 0.02,
               close_min_s: 0.2, close_timeout_s: 8.0, pregrasp_size: null,
               regrasp_shape: pinch_grasp}
  naive_grasp:    # Sec. 5.1's baseline: forward 10 cm or to contact, close, squeeze
    # (the factory adds approach_to, the grasp point a compiled task's guarded move already
    #  stands the tool at: the forward move ends at its depth too; the campaign passes null)
    implementation: naive_grasp
    requires: [arm, hand, tactile]
    defaults: {hand_shape: cylindrical, max_approach: 0.10, contact_force: 1.0, grip_force: 10.0,
               velocity: 0.03, force_threshold: 2.0, close_speed: 0.8, settle_time: 0.5,
               control_rate: 60, preshape_min_s: 0.3, preshape_max_s: 2.5,
               preshape_still_speed: 0.02, close_min_s: 0.2, close_timeout_s: 8.0,
               pregrasp_size: null}
  transport:      # Sec. 4.2, Eq. 3: move, push and transport
    implementation: transport
    requires: [arm]
    defaults: {mode: free, fixed_axes: [], max_velocity: 0.25, max_angular_velocity: 1.0,
               max_acceleration: 1.0, force_threshold: null, position_tolerance: 0.005,
               orientation_tolerance: 0.05, hand_shape: null, hold: false,
               joint_speed_scale: 0.5, settle_timeout: 2.0, control_rate: 30}
  place:          # Sec. 4.3, Eq. 4
    implementation: place
    requires: [arm, wrist_ft]
    defaults: {velocity: 0.03, force_threshold: 4.0, max_distance: 0.30, direction: [0, 0, -1],
               hold: true, stall_time: 0.25, control_rate: 30}
  slide:          # Sec. 4.5, Eq. 6
    implementation: slide
    requires: [arm, wrist_ft]
    defaults: {force_min: 6.0, force_max: 12.0, velocity: 0.05, down_velocity: 0.02,
               position_tolerance: 0.01, hand_shape: hook, max_press: 0.25, gain: 2.0,
               accel: 0.5, debounce: 0.15, control_rate: 60, mode: guarded,
               contact_stiffness: 1000.0,   # N/m: the three-finger hand's pad compliance (hand.contact_stiffness, default 1000 N/m)
               preshape_min_s: 0.3, preshape_max_s: 2.5, preshape_still_speed: 0.02}
  release:        # Sec. 4.4, Eq. 5
    implementation: release
    requires: [arm, hand]
    defaults: {hand_shape: open, open_time: 1.5, retreat_velocity: 0.03, retreat_distance: 0.08,
               force_threshold: 2.0, open_tolerance: 0.004, control_rate: 30,
               # an object wedged between F1 and F2 (side by side at spread 0, 2.8 cm apart:
               # knuckles 0.05 m apart, fingers 2.2 cm wide) stays in the hand opened flat;
               # the spherical preshape turns them 60 deg apart, knuckles 0.05 + 2 x 0.05 x
               # sin 60 = 0.137 m apart: 11.5 cm between them, more than any object the hand
               # takes lies across them (uji.urdf: spread axes +-0.025 m, knuckles 0.05 beyond)
               jammed_shape: spherical_preshape}
primitives:       # Table 3
  grasp: {controller: robust_grasp, other_parameters: "Pregrasp size, grasp preshape",
          parameters: [pregrasp_size, hand_shape, grip_force, velocity],
          requires: [arm, wrist_ft, tactile]}
  move: {controller: transport, other_parameters: "-", parameters: [path, movement, distance],
         requires: [arm], stand_off: {free: 0.12, guarded: 0.02, constrained: 0.12}}
  push: {controller: transport, other_parameters: "-", parameters: [path, movement],
         requires: [arm], defaults: {mode: guarded, max_velocity: 0.05}}
  transport: {controller: transport, other_parameters: "Obstacles, trajectory, constraints",
              parameters: [path, movement, fixed_axes, acceleration], requires: [arm],
              defaults: {mode: guarded, max_velocity: 0.15, hold: true}}
  place: {controller: place, other_parameters: Contact threshold, parameters: [force_threshold],
          requires: [arm, wrist_ft]}
  slide: {controller: slide, other_parameters: Slide force threshold, parameters: [path, force_range],
          requires: [arm, wrist_ft]}
  release: {controller: release, other_parameters: Hand position, parameters: [hand_shape, distance],
            requires: [arm]}
events:
  success:
    combine: all
    detectors: [{implementation: controller_done, requires: [], params: {}}]
  failure:        # beyond Table 2: the primitive ended without success
    combine: all
    detectors: [{implementation: controller_failed, requires: [], params: {}}]
  grasp_stable:   # two or more fingertips feel the object and the fingers stopped on it
    combine: all
    detectors:
      - {implementation: tactile_contact, requires: [tactile],
         params: {min_force: 0.5, min_pads: 2, debounce: 0.1}}
      - {implementation: finger_closure, requires: [joint_encoders], negate: true,
         params: {closed: 0.95}}
  grasp_lost:     # fingertips lost the object, the fingers closed on nothing, or the load is gone
    combine: any
    detectors:
      - {implementation: tactile_release, requires: [tactile],
         params: {max_force: 0.2, min_pads: 2, debounce: 0.1}}
      - {implementation: finger_closure, requires: [joint_encoders], params: {closed: 0.95}}
  timeout:
    combine: all
    detectors: [{implementation: timer, requires: [clock], params: {}}]
  hardware_failure:
    combine: any
    detectors:
      - {implementation: physics_fault, requires: [arm], params: {max_velocity: 20.0}}
      - {implementation: joint_limits, requires: [joint_encoders], params: {margin: 0.05}}
hand:
  kind: three_finger
  closing_axis: [1, 0, 0]   # tool frame: F3 opposes F1 and F2 along tool x (tests/sim/test_side_grasp.py checks the pads)
  palm_depth: 0.10   # m, tool z: the palm's face behind the tool point (collision boxes; tests/sim/test_side_grasp.py)
  fallbacks: {parallel_preshape: pinch_grasp_preshape, parallel: pinch_grasp}
  # where a shape meets what the arm moves against, in the tool frame (default: the tool point,
  # the grasp centre 0.10 m beyond the palm): the closed BH8-282 fist pushes with its curled
  # fingers' backs, 3.7 cm behind it (measured on the model: tests/sim/test_bhand.py)
  work_points: {closed: [0.0, 0.0, -0.037]}
  joints: [finger_spread_joint, finger1_proximal_joint, finger1_distal_joint,
           finger2_proximal_joint, finger2_distal_joint, finger3_proximal_joint, finger3_distal_joint]
  # the fingers in order, each with its joints (proximal, distal) and fingertip pad (a tactile pad)
  fingers:
    F1: {joints: [finger1_proximal_joint, finger1_distal_joint], pad: finger1_tip}
    F2: {joints: [finger2_proximal_joint, finger2_distal_joint], pad: finger2_tip}
    F3: {joints: [finger3_proximal_joint, finger3_distal_joint], pad: finger3_tip}
  spread: {joint: finger_spread_joint, mirror: finger2_spread_joint}   # turns F1 and F2 together
  # which touching fingers make an opposed grasp: F3 against F1 or F2; F1 against F2 once the
  # spread turns them towards each other (rad)
  opposition:
    - {sides: [[F3], [F1, F2]]}
    - {sides: [[F1], [F2]], min_spread: 1.2}
  rubber_links: [hand_base, finger1_knuckle, finger2_knuckle]   # covered like the fingers
  # joint targets (rad) in `joints` order: [spread, F1 proximal, F1 distal, F2 proximal, F2 distal,
  # F3 proximal, F3 distal]. The BH8-282's proximal zero lies in the palm plane (open: the hand
  # flat, 0.31 m tip to tip); the preshapes hold the pads vertical (proximal 0.624 = 35.7 deg,
  # distal 0.214 = 48/140 of it: 0.188 m between opposing pads), narrowed by a grasp's
  # `pregrasp_size`. A grasp shape is where the fingers close to (each stops at contact); distal
  # follows proximal linearly from the preshape to it. Spread 0: F1 and F2 oppose F3.
  shapes:
    open: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    closed: [0.0, 2.443, 0.838, 2.443, 0.838, 2.443, 0.838]
    cylindrical_preshape: [0.0, 0.624, 0.214, 0.624, 0.214, 0.624, 0.214]
    cylindrical: [0.0, 2.443, 0.838, 2.443, 0.838, 2.443, 0.838]
    spherical_preshape: [1.047, 0.624, 0.214, 0.624, 0.214, 0.624, 0.214]
    spherical: [1.047, 2.443, 0.838, 2.443, 0.838, 2.443, 0.838]
    pinch_grasp_preshape: [0.0, 0.624, 0.214, 0.624, 0.214, 0.624, 0.214]
    # the distal links keep the preshape's angle: the fingertips meet on the axis at 1.70
    pinch_grasp: [0.0, 1.70, 0.214, 1.70, 0.214, 1.70, 0.214]
    # beyond the paper: the BH8-282's two-finger pinch (README "Hand shapes"), which the uji hook
    # gives a pinch_grasp of an object narrower than F1-F2's 2.8 cm gap: spread 90 deg turns F1
    # and F2 to face each other (pads vertical, 0.237 m apart at the preshape's 0.624); F3 stays
    # open in the palm plane (the firmware holds a finger the grasp leaves at its preshape). F1
    # and F2 close as the real hand's, distal coupled 48/140 (to the closed 2.443, 0.838): with
    # the fingertips on the table a finger first meets a 2 cm cube's side 2 mm above its tip;
    # with the distal held at 0.214 (as pinch_grasp) its inner face met the cube's top edge
    # 2 cm up and the cube tilted 14-17 deg in the hand (small_cube, seeds 0-7, +-5 mm, 0.3 rad)
    two_finger_pinch_preshape: [1.571, 0.624, 0.214, 0.624, 0.214, 0.0, 0.0]
    two_finger_pinch: [1.571, 2.443, 0.838, 2.443, 0.838, 0.0, 0.0]
    # proximal along the approach, distal bent 48 + 42 deg back across it (a J)
    hook: [0.0, 1.571, 0.838, 1.571, 0.838, 1.571, 0.838]
  pad_friction: 1.2       # fingers and pads (rubber); pybullet multiplies it with the object's
  max_force: 20.0         # N per fingertip (Barrett: 2 kg per finger)
