# a box carried in a straight line at z = 0.12 across a 15 cm wall: MPC508 at the blocked waypoint
statemachine:
  name: path_through_obstacle
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: box, shape: box, size: [0.05, 0.05, 0.08], mass: 0.12, position: [0.3, 0.55, 0.04], approach: [0, 0, -1]}
    obstacles:
      - {name: tall_wall, shape: box, size: [0.02, 0.3, 0.15], position: [0.2, 0.55, 0.075]}
  states:
    - {name: grasp, type: grasp, object: box}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.3, 0.55, 0.12]}]}
    - {name: over, type: transport, movement: guarded, path: [{position: [0.05, 0.55, 0.12]}]}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: lift, destination: over, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: over, destination: success_end, events: [success, grasp_stable]}
    - {origin: over, destination: fail_end, events: [{timeout: {duration: 20}}]}
