# a side grasp of a bottle straight in front of the Melfa: its wrist cannot fold back that far
statemachine:
  name: side_out_of_reach
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: bottle, shape: cylinder, size: [0.03, 0.15], mass: 0.15,
         position: [0.2, 0.6, 0.075], approach: [0, 1, 0]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: bottle}
    - {name: grasp_object, type: grasp, object: bottle}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: grasp_object, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: grasp_object, destination: success_end, events: [success, grasp_stable]}
    - {origin: grasp_object, destination: fail_end, events: [{timeout: {duration: 20}}]}
