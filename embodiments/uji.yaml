# UJI Tombatossals, right arm: Mitsubishi PA10-7C, JR3 wrist force-torque sensor, three-finger
# (Barrett BH8-282-like) hand with fingertip tactile sensors. The paper's main platform (Sec. 4, Table 3).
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
  tactile: {pads: [finger1_tip, finger2_tip, finger3_tip]}
  joint_encoders: {}
# --- lowering: the controller catalogue, the mapping of Table 3, and the event detectors ---
controllers:
  robust_grasp:   # Fig. 4: alignment (Eq. 1), sliding grasp (Eq. 2), force adaptation
    implementation: robust_grasp
    requires: [arm, hand, wrist_ft, tactile]
    defaults: {hand_shape: cylindrical, vx: 0.02, vz: 0.03, torque_threshold: 0.07,
               fz_threshold: 2.0, contact_force: 1.0, grip_force: 10.0, max_approach: 0.30,
               close_speed: 0.8, settle_time: 0.5, max_retries: 2, retreat: 0.03, accel: 1.0,
               correction_time: 0.3, max_reversals: 3, control_rate: 60,
               preshape_min_s: 0.3, preshape_max_s: 2.5, preshape_still_speed: 0.02,
               close_min_s: 0.2, close_timeout_s: 8.0}
  naive_grasp:    # Sec. 5.1's baseline: forward 10 cm or to contact, close, squeeze
    implementation: naive_grasp
    requires: [arm, hand, tactile]
    defaults: {hand_shape: cylindrical, max_approach: 0.10, contact_force: 1.0, grip_force: 10.0,
               velocity: 0.03, force_threshold: 2.0, close_speed: 0.8, settle_time: 0.5,
               control_rate: 60, preshape_min_s: 0.3, preshape_max_s: 2.5, preshape_still_speed: 0.02,
               close_min_s: 0.2, close_timeout_s: 8.0}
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
               accel: 0.5, debounce: 0.15, control_rate: 60,
               preshape_min_s: 0.3, preshape_max_s: 2.5, preshape_still_speed: 0.02}
  release:        # Sec. 4.4, Eq. 5
    implementation: release
    requires: [arm, hand]
    defaults: {hand_shape: open, open_time: 1.5, retreat_velocity: 0.03, retreat_distance: 0.08,
               force_threshold: 2.0, open_tolerance: 0.004, control_rate: 30}
primitives:       # Table 3
  grasp: {controller: robust_grasp, other_parameters: "Pregrasp size, grasp preshape",
          parameters: [hand_shape, grip_force, velocity], requires: [arm, wrist_ft, tactile]}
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
  fallbacks: {parallel_preshape: pinch_grasp_preshape, parallel: pinch_grasp}
  # where a shape meets what the arm moves against, in the tool frame (default: the tool point,
  # the grasp centre 0.10 m beyond the palm): the closed fist pushes with its curled fingers
  work_points: {closed: [0.0, 0.0, -0.08]}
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
  # F3 proximal, F3 distal]. A grasp shape is where the fingers close to (each stops at contact);
  # distal follows proximal linearly from the preshape to it. Spread 0: F1 and F2 oppose F3.
  shapes:
    open: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    closed: [0.0, 2.44, 0.84, 2.44, 0.84, 2.44, 0.84]
    cylindrical_preshape: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    cylindrical: [0.0, 2.44, 0.84, 2.44, 0.84, 2.44, 0.84]
    spherical_preshape: [1.047, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    spherical: [1.047, 2.44, 0.84, 2.44, 0.84, 2.44, 0.84]
    pinch_grasp_preshape: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    pinch_grasp: [0.0, 1.6, 0.0, 1.6, 0.0, 1.6, 0.0]
    hook: [0.0, 1.571, 0.838, 1.571, 0.838, 1.571, 0.838]
  pad_friction: 1.2       # fingers and pads (rubber); pybullet multiplies it with the object's
  max_force: 20.0         # N per fingertip (Barrett: 2 kg per finger)
