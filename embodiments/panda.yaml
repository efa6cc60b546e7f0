# Franka Emika Panda (pybullet_data's model) with its parallel gripper and a wrist wrench sensor
# modelled as a fixed joint between flange and hand.
name: panda
summary: Franka Panda 7-DOF arm, parallel gripper, wrist force-torque at the flange
model: {urdf: models/panda.urdf}
task_frame: {base_position: [0.2, 0.0, 0.0], base_orientation: [0, 0, 90]}
workspace: {min: [-0.1, 0.42, 0.0], max: [0.5, 0.72, 0.3]}   # m, task frame: where the tool reaches pointing down (`mpc embodiment check` solves IK at its centre and corners)
arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  flange: panda_link8
  tool: panda_grasptarget
  home: [0.0, -0.312, 0.0, -2.344, 0.0, 2.032, 0.785]   # tool down at (0.2, 0.45, 0.35), x along task +y
  max_joint_velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
sensors:
  wrist_ft: {joint: panda_ft_joint}
  tactile: {pads: [panda_leftfinger, panda_rightfinger]}
  joint_encoders: {}
# --- lowering: the controller catalogue, the mapping (Table 3 with a parallel gripper), detectors ---
controllers:
  grasp:          # parallel gripper: close to contact, tactile force adaptation
    implementation: grasp
    requires: [arm, hand, tactile]
    defaults: {hand_shape: parallel, contact_force: 2.0, grip_force: 20.0, close_velocity: 0.05,
               settle_time: 0.3, timeout: 5.0, adapt_gain: 2.0, control_rate: 30,
               # the approach from a stand-off to the grasp point (controllers/grasp.py): at
               # 0.05 m/s the tool goes 1.7 mm in one 30 Hz tick past first contact; 3 N is
               # over the hand's inertia at the line's 0.2 m/s^2 and the filtered F/T noise
               approach_velocity: 0.05, approach_force: 3.0}
  transport:      # move, push and transport, Eq. 3 with the wrist F/T
    implementation: transport
    requires: [arm]
    defaults: {mode: free, fixed_axes: [], max_velocity: 0.25, max_angular_velocity: 1.0,
               max_acceleration: 1.0, force_threshold: null, position_tolerance: 0.005,
               orientation_tolerance: 0.05, hand_shape: null, hold: false,
               joint_speed_scale: 0.5, settle_timeout: 2.0, control_rate: 30}
  place:
    implementation: place
    requires: [arm, wrist_ft]
    defaults: {velocity: 0.03, force_threshold: 4.0, max_distance: 0.30, direction: [0, 0, -1],
               hold: true, stall_time: 0.25, control_rate: 30}
  slide:
    implementation: slide
    requires: [arm, wrist_ft]
    defaults: {force_min: 2.0, force_max: 8.0, velocity: 0.05, down_velocity: 0.02,
               position_tolerance: 0.01, hand_shape: closed, max_press: 0.25, gain: 2.0,
               accel: 0.5, debounce: 0.15, control_rate: 60, mode: guarded,
               contact_stiffness: 30000.0,   # N/m: the finger <contact> stiffness in models/panda.urdf
               preshape_min_s: 0.3, preshape_max_s: 2.5, preshape_still_speed: 0.02}
  release:
    implementation: release
    requires: [arm, hand]
    defaults: {hand_shape: open, open_time: 1.0, retreat_velocity: 0.03, retreat_distance: 0.08,
               force_threshold: 2.0, open_tolerance: 0.004, control_rate: 30,
               jammed_shape: null}   # nothing beside a jaw to wedge an object
primitives:
  grasp: {controller: grasp, other_parameters: Grasp preshape, parameters: [hand_shape, grip_force],
          requires: [arm, tactile]}
  move: {controller: transport, other_parameters: Trajectory, parameters: [path, movement, distance],
         requires: [arm], stand_off: {free: 0.12, guarded: 0.02, constrained: 0.12}}
  push: {controller: transport, other_parameters: Trajectory, parameters: [path, movement],
         requires: [arm], defaults: {mode: guarded, max_velocity: 0.05}}
  transport: {controller: transport, other_parameters: "Trajectory, constraints",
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
  grasp_stable:
    combine: all
    detectors:
      - {implementation: tactile_contact, requires: [tactile],
         params: {min_force: 1.0, min_pads: 2, debounce: 0.1}}
      - {implementation: finger_closure, requires: [joint_encoders], negate: true,
         params: {closed: 0.95}}
  grasp_lost:
    combine: any
    detectors:
      - {implementation: tactile_release, requires: [tactile],
         params: {max_force: 0.3, min_pads: 2, debounce: 0.1}}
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
  kind: parallel
  closing_axis: [0, 1, 0]   # tool frame: the jaws close along tool y (tests/sim/test_side_grasp.py checks the pads)
  palm_depth: 0.035   # m, tool z: the palm's face behind the tool point (collision boxes; tests/sim/test_side_grasp.py)
  fallbacks: {pinch_grasp_preshape: parallel_preshape, pinch_grasp: parallel,
              cylindrical_preshape: parallel_preshape, cylindrical: parallel,
              spherical_preshape: parallel_preshape, spherical: parallel,
              hook: closed}   # slide presses on the object with the closed fingers
  joints: [panda_finger_joint1, panda_finger_joint2]
  fingers:           # the jaws, each with its joint and tactile pad
    left: {joints: [panda_finger_joint1], pad: panda_leftfinger}
    right: {joints: [panda_finger_joint2], pad: panda_rightfinger}
  opposition: [{sides: [[left], [right]]}]   # the two jaws oppose each other
  # finger joint q = each finger's opening (m), 0 .. 0.04
  shapes: {open: [0.04, 0.04], closed: [0.0, 0.0], parallel_preshape: [0.04, 0.04],
           parallel: [0.0, 0.0]}
  max_force: 20.0       # N per finger (URDF effort)
  max_speed: 0.2        # m/s per finger (URDF velocity)
  pad_friction: 1.5     # assumption: rubber finger pads (the URDF says 1.0)
