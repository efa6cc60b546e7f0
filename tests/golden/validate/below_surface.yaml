# An approach from below the table (the hand moves along `approach`: 0 0 1 comes up through the
# table, MPC206) and an object below the surface (MPC205); errors, since the task describes its
# surface.
statemachine:
  name: below_surface
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: box, shape: box, size: [0.05, 0.05, 0.10], mass: 0.15,
         position: [0.2, 0.6, 0.05], approach: [0, 0, 1]}
      - {name: sunk, shape: cylinder, size: [0.03, 0.12], mass: 0.15,
         position: [0.3, 0.6, -0.5], approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: box}
    - {name: grasp_object, type: grasp, object: box}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: grasp_object, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: grasp_object, destination: success_end, events: [success, grasp_stable]}
    - {origin: grasp_object, destination: fail_end, events: [{timeout: {duration: 20}}]}
