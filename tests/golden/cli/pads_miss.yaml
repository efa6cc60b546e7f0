# a 30 cm box along a 45 degree approach on the Panda: its palm keeps the tool 9.4 cm before
# the box's centre, where the pads close beside the box's top edge (MPC351)
statemachine:
  name: pads_miss
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: post, shape: box, size: [0.05, 0.05, 0.30], mass: 0.15,
         position: [0.2, 0.55, 0.15], approach: [0.7071, 0, -0.7071]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: post}
    - {name: grasp_object, type: grasp, object: post}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: grasp_object, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: grasp_object, destination: success_end, events: [success, grasp_stable]}
    - {origin: grasp_object, destination: fail_end, events: [{timeout: {duration: 20}}]}
