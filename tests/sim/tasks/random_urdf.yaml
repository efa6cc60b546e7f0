# pybullet_data random_urdfs/012 (a mesh blob 9.2 cm across) on the table: its geometry reaches
# 4.9 cm below its URDF origin (its bounding box), so its origin stands at z 0.0492 (at 0.03 it would start 17 mm
# inside the table, which the run refuses: MPC705, its hint gives this z). Grasped from above
# and lifted: the goal, lifted at least 10 cm from where it rests, not tipped.
statemachine:
  name: random_urdf
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: thing, shape: mesh, mesh: random_urdfs/012/012.urdf, mass: 0.1, position: [0.2, 0.6, 0.0492],
         approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: thing, distance: 0.12}
    - {name: preshape, type: move, movement: guarded, hand_shape: parallel_preshape, object: thing, velocity: 0.1}
    - {name: grasp, type: grasp, object: thing}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.2, 0.6, 0.22]}], velocity: 0.15}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: preshape, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: preshape, destination: grasp, events: [success]}
    - {origin: preshape, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [failure]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: lift, destination: success_end, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [grasp_lost]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 20}}]}
