statemachine:
  name: push_until_contact
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: blocker, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1, position: [0.25, 0.5, 0.025],
         approach: [1, 0, 0]}
    obstacles:
      - {name: wall, shape: box, size: [0.02, 0.3, 0.04], position: [0.41, 0.5, 0.02]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: closed, path: [{position: [0.15, 0.5, 0.12]}]}
    - {name: lower, type: move, movement: guarded, path: [{position: [0.15, 0.5, 0.035]}], velocity: 0.1}
    - {name: push_object, type: push, movement: guarded, object: blocker, velocity: 0.05,
       path: [{position: [0.5, 0.5, 0.035]}], force_threshold: 8}
    - {name: retreat, type: move, movement: guarded, path: [{position: [0.3, 0.5, 0.15]}]}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: lower, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: lower, destination: push_object, events: [success]}
    - {origin: lower, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: push_object, destination: retreat, events: [success]}
    - {origin: push_object, destination: fail_end, events: [failure]}
    - {origin: push_object, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: retreat, destination: success_end, events: [success]}
    - {origin: retreat, destination: fail_end, events: [{timeout: {duration: 10}}]}
