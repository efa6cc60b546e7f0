name: weak
summary: Mitsubishi RV-3SB 6-DOF arm, WRT-102 / PG-70 parallel gripper with tactile
  jaws, no wrist F/T
model:
  urdf: models/melfa.urdf
task_frame:
  base_position:
  - 0.2
  - 0.15
  - 0.0
  base_orientation:
  - 0
  - 0
  - 90
workspace:
  min:
  - 0.0
  - 0.45
  - 0.0
  max:
  - 0.4
  - 0.66
  - 0.35
arm:
  joints:
  - joint1
  - joint2
  - joint3
  - joint4
  - joint5
  - joint6
  flange: flange
  tool: tool
  home:
  - 0.0
  - -0.405
  - 0.909
  - 0.0
  - 1.067
  - 0.0
  max_joint_velocity:
  - 4.36
  - 3.26
  - 4.36
  - 7.19
  - 7.19
  - 11.52
sensors:
  joint_encoders: {}
controllers:
  grasp:
    implementation: grasp
    requires:
    - arm
    - hand
    - tactile
    defaults:
      hand_shape: parallel
      contact_force: 2.0
      grip_force: 15.0
      close_velocity: 0.05
      settle_time: 0.3
      timeout: 5.0
      adapt_gain: 2.0
      control_rate: 30
      approach_velocity: 0.05
      approach_force: 3.0
  move:
    implementation: transport
    requires:
    - arm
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
  transport:
    implementation: transport
    requires:
    - arm
    - tactile
    defaults:
      mode: guarded
      fixed_axes: []
      max_velocity: 0.15
      max_angular_velocity: 0.8
      max_acceleration: 0.5
      force_threshold: null
      position_tolerance: 0.005
      orientation_tolerance: 0.05
      hand_shape: null
      hold: true
      joint_speed_scale: 0.5
      settle_timeout: 2.0
      control_rate: 30
  release:
    implementation: release
    requires:
    - arm
    - hand
    defaults:
      hand_shape: open
      open_time: 1.0
      retreat_velocity: 0.05
      retreat_distance: 0.05
      force_threshold: null
      open_tolerance: 0.004
      control_rate: 30
      jammed_shape: null
  place:
    implementation: place
    requires:
    - arm
    - tactile
    defaults:
      velocity: 0.03
      force_threshold: 3.0
      max_distance: 0.3
      direction:
      - 0
      - 0
      - -1
      hold: true
      stall_time: 0.25
      control_rate: 30
primitives:
  grasp:
    controller: grasp
    other_parameters: Grasp preshape
    parameters:
    - hand_shape
    - grip_force
    requires:
    - arm
    - tactile
  move:
    controller: move
    other_parameters: Trajectory
    parameters:
    - path
    - movement
    - distance
    requires:
    - arm
    stand_off:
      free: 0.12
      guarded: 0.02
      constrained: 0.12
  push:
    controller: move
    other_parameters: Trajectory
    parameters:
    - path
    - movement
    requires:
    - arm
    defaults:
      mode: guarded
      max_velocity: 0.05
  transport:
    controller: transport
    other_parameters: Trajectory, constraints
    parameters:
    - path
    - movement
    - fixed_axes
    requires:
    - arm
    - tactile
  place:
    controller: transport
    other_parameters: Trajectory, constraints
    parameters:
    - path
    - movement
    - fixed_axes
    - force_threshold
    requires:
    - arm
    - tactile
    defaults:
      mode: guarded
      max_velocity: 0.03
      force_threshold: 3.0
  slide: null
  release:
    controller: release
    other_parameters: Hand position
    parameters:
    - hand_shape
    - distance
    requires:
    - arm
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
      requires:
      - tactile
      params:
        min_force: 1.0
        min_pads: 2
        debounce: 0.1
    - implementation: finger_closure
      requires:
      - joint_encoders
      negate: true
      params:
        closed: 0.95
  grasp_lost: null
  timeout:
    combine: all
    detectors:
    - implementation: timer
      requires:
      - clock
      params: {}
  hardware_failure:
    combine: any
    detectors:
    - implementation: physics_fault
      requires:
      - arm
      params:
        max_velocity: 20.0
    - implementation: joint_limits
      requires:
      - joint_encoders
      params:
        margin: 0.05
hand:
  kind: parallel
  closing_axis:
  - 0
  - 1
  - 0
  palm_depth: 0.035
  fallbacks:
    pinch_grasp_preshape: parallel_preshape
    pinch_grasp: parallel
    cylindrical_preshape: parallel_preshape
    cylindrical: parallel
    spherical_preshape: parallel_preshape
    spherical: parallel
  joints:
  - finger_left_joint
  - finger_right_joint
  fingers:
    left:
      joints:
      - finger_left_joint
    right:
      joints:
      - finger_right_joint
  opposition:
  - sides:
    - - left
    - - right
  shapes:
    open:
    - 0.034
    - 0.034
    closed:
    - 0.0
    - 0.0
    parallel_preshape:
    - 0.034
    - 0.034
    parallel:
    - 0.0
    - 0.0
  max_force: 100.0
  max_speed: 0.083
  pad_friction: 1.0
