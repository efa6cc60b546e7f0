# mypanda: written by `mpc embodiment init panda.urdf` from the model alone.
# Every value below was inferred; each comment says how. Check it with
# `mpc embodiment check mypanda.yaml` and see docs/ADD_A_ROBOT.md.
name: reach
summary: 'mypanda: 7-DOF arm, 2-joint parallel gripper, wrist force-torque'
# the model: pybullet_data:PATH, or a path relative to this file's folder or to a folder of
# MPC_MODEL_PATH (models elsewhere are refused)
model: {urdf: models/panda_light.urdf}
# the base at the near edge of the table, facing +y (like the shipped robots), moved nearer the task
# region for a short arm (top-down reach 0.80 m)
task_frame:
  base_position: [0.2, 0.015, 0.0]
  base_orientation: [0.0, 0.0, 90.0]
# where the tool reaches pointing down (m, task frame): a box centred on the task region, its width,
# top and depth grown in 5 cm steps while IK reaches its centre and corners
workspace:
  min: [-0.5, 0.2, 0.0]
  max: [0.9, 1.5, 0.8]
# arm: the serial chain of movable joints from the base until the model branches into fingers;
# flange = its last link; tool = that link plus the grasp centre between the fingertips, 20 mm back
# from their ends (xyz m, rpy degrees); home = IK with the tool pointing down above the workspace;
# max_joint_velocity = the URDF's limits (use the data sheet's if those are placeholders)
arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  flange: panda_link7
  tool:
    link: panda_link7
    xyz: [0.0, 0.0, 0.2032]
    rpy: [0.0, 0.0, 135.0]
  home: [0.015, 0.026, -0.015, -1.997, 0.0, 2.023, -2.357]
  max_joint_velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
# wrist_ft: the fixed joint nearest the hand; tactile pads: the fingertip links
sensors:
  wrist_ft: {joint: panda_ft_joint}
  tactile:
    pads: [panda_leftfinger, panda_rightfinger]
  joint_encoders: {}
# --- lowering: copied from embodiments/panda.yaml (the closest shipped robot: a parallel gripper) ---
controllers:
  grasp:
    implementation: grasp
    requires: [arm, hand, tactile]
    defaults: {hand_shape: parallel, contact_force: 2.0, grip_force: 20.0, close_velocity: 0.05, settle_time: 0.3,
      timeout: 5.0, adapt_gain: 2.0, control_rate: 30, approach_velocity: 0.05, approach_force: 3.0}
  transport:
    implementation: transport
    requires: [arm]
    defaults:
      mode: free
      fixed_axes: []
      max_velocity: 0.25
      max_angular_velocity: 1.0
      max_acceleration: 1.0
      force_threshold: null
      position_tolerance: 0.005
      orientation_tolerance: 0.05
      hand_shape: null
      hold: false
      joint_speed_scale: 0.5
      settle_timeout: 2.0
      control_rate: 30
  place:
    implementation: place
    requires: [arm, wrist_ft]
    defaults:
      velocity: 0.03
      force_threshold: 4.0
      max_distance: 0.3
      direction: [0, 0, -1]
      hold: true
      stall_time: 0.25
      control_rate: 30
  slide:
    implementation: slide
    requires: [arm, wrist_ft]
    defaults: {force_min: 2.0, force_max: 8.0, velocity: 0.05, down_velocity: 0.02, position_tolerance: 0.01,
      hand_shape: closed, max_press: 0.25, gain: 2.0, accel: 0.5, debounce: 0.15, control_rate: 60, mode: guarded,
      contact_stiffness: 30000.0, preshape_min_s: 0.3, preshape_max_s: 2.5, preshape_still_speed: 0.02}
  release:
    implementation: release
    requires: [arm, hand]
    defaults: {hand_shape: open, open_time: 1.0, retreat_velocity: 0.03, retreat_distance: 0.08, force_threshold: 2.0,
      open_tolerance: 0.004, control_rate: 30, jammed_shape: null}
primitives:
  grasp:
    controller: grasp
    other_parameters: Grasp preshape
    parameters: [hand_shape, grip_force]
    requires: [arm, tactile]
  move:
    controller: transport
    other_parameters: Trajectory
    parameters: [path, movement, distance]
    requires: [arm]
    stand_off: {free: 0.12, guarded: 0.02, constrained: 0.12}
  push:
    controller: transport
    other_parameters: Trajectory
    parameters: [path, movement]
    requires: [arm]
    defaults: {mode: guarded, max_velocity: 0.05}
  transport:
    controller: transport
    other_parameters: Trajectory, constraints
    parameters: [path, movement, fixed_axes, acceleration]
    requires: [arm]
    defaults: {mode: guarded, max_velocity: 0.15, hold: true}
  place:
    controller: place
    other_parameters: Contact threshold
    parameters: [force_threshold]
    requires: [arm, wrist_ft]
  slide:
    controller: slide
    other_parameters: Slide force threshold
    parameters: [path, force_range]
    requires: [arm, wrist_ft]
  release:
    controller: release
    other_parameters: Hand position
    parameters: [hand_shape, distance]
    requires: [arm]
events:
  success:
    combine: all
    detectors:
    - implementation: controller_done
      requires: []
      params: {}
  failure:
    combine: all
    detectors:
    - implementation: controller_failed
      requires: []
      params: {}
  grasp_stable:
    combine: all
    detectors:
    - implementation: tactile_contact
      requires: [tactile]
      params: {min_force: 1.0, min_pads: 2, debounce: 0.1}
    - implementation: finger_closure
      requires: [joint_encoders]
      negate: true
      params: {closed: 0.95}
  grasp_lost:
    combine: any
    detectors:
    - implementation: tactile_release
      requires: [tactile]
      params: {max_force: 0.3, min_pads: 2, debounce: 0.1}
    - implementation: finger_closure
      requires: [joint_encoders]
      params: {closed: 0.95}
  timeout:
    combine: all
    detectors:
    - implementation: timer
      requires: [clock]
      params: {}
  hardware_failure:
    combine: any
    detectors:
    - implementation: physics_fault
      requires: [arm]
      params: {max_velocity: 20.0}
    - implementation: joint_limits
      requires: [joint_encoders]
      params: {margin: 0.05}
# hand: the movable joints after the arm (panda_finger_joint1, panda_finger_joint2); each finger's
# first joint drives (actuated), the other coupled joints are passive: URDF <mimic> joints geared to
# their leaders; closed = where the fingertips come nearest over each drive's travel, open = 10 cm
# wider or the far end of it (fingertips 0.106 m apart open, 0.026 m closed, between their centres);
# levers (m): how fast each revolute drive's fingertip closes per unit of its speed, through the
# linkage, where it touches a 5 cm box; max_force (N per pad) and max_speed: the URDF's effort (over
# the lever, at most 50 N) and velocity of the drive joints
hand:
  kind: parallel
  fallbacks: {pinch_grasp_preshape: parallel_preshape, pinch_grasp: parallel, cylindrical_preshape: parallel_preshape,
    cylindrical: parallel, spherical_preshape: parallel_preshape, spherical: parallel, hook: closed}
  joints: [panda_finger_joint1, panda_finger_joint2]
  palm_depth: 0.0285
  fingers:
    left:
      joints: [panda_finger_joint1]
      pad: panda_leftfinger
    right:
      joints: [panda_finger_joint2]
      pad: panda_rightfinger
  opposition:
  - sides:
    - [left]
    - [right]
  shapes:
    open: [0.04, 0.04]
    closed: [0.04, 0.04]
    parallel_preshape: [0.04, 0.04]
    parallel: [0.0, 0.0]
  max_force: 20.0
  max_speed: 0.2
  pad_friction: 1.5
