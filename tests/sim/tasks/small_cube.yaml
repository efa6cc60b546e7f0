# A 2 cm, 20 g cube picked from above with the fingertip grasp and lifted: the goal, lifted at
# least 10 cm, not tilted over (tilt < 15 degrees).
statemachine:
  name: small_cube
  environment:
    surface:
      position: [0.2, 0.55]
      size: [1.0, 0.8]
      height: 0.0
    objects:
    - name: dice
      shape: box
      size: [0.02, 0.02, 0.02]
      mass: 0.02
      position: [0.2, 0.6, 0.01]
      approach: [0, 0, -1]
  states:
  - {name: approach, type: move, movement: free, hand_shape: open, object: dice, distance: 0.12}
  - {name: preshape, type: move, movement: guarded, hand_shape: pinch_grasp_preshape, object: dice, velocity: 0.1}
  - {name: grasp, type: grasp, object: dice, hand_shape: pinch_grasp}
  - name: lift
    type: transport
    movement: guarded
    path:
    - position: [0.2, 0.6, 0.15]
    velocity: 0.15
  - {name: success_end, type: success}
  - {name: fail_end, type: failure}
  transitions:
  - origin: approach
    destination: preshape
    events: [success]
  - origin: approach
    destination: fail_end
    events:
    - timeout: {duration: 20}
  - origin: preshape
    destination: grasp
    events: [success]
  - origin: preshape
    destination: fail_end
    events:
    - timeout: {duration: 20}
  - origin: grasp
    destination: lift
    events: [success, grasp_stable]
  - origin: grasp
    destination: fail_end
    events: [failure]
  - origin: grasp
    destination: fail_end
    events: [grasp_lost]
  - origin: grasp
    destination: fail_end
    events:
    - timeout: {duration: 20}
  - origin: lift
    destination: success_end
    events: [success, grasp_stable]
  - origin: lift
    destination: fail_end
    events: [grasp_lost]
  - origin: lift
    destination: fail_end
    events:
    - timeout: {duration: 20}
