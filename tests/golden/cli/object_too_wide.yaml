# a long box grasped from the side across its length: the Panda's jaws open to 72 mm
statemachine:
  name: object_too_wide
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: plank, shape: box, size: [0.2, 0.04, 0.1], mass: 0.2,
         position: [0.2, 0.6, 0.05], approach: [0, 1, 0]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: plank}
    - {name: grasp_object, type: grasp, object: plank}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: grasp_object, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: grasp_object, destination: success_end, events: [success, grasp_stable]}
    - {origin: grasp_object, destination: fail_end, events: [{timeout: {duration: 20}}]}
