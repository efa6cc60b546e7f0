statemachine:
  name: t
  environment:
    objects:
    - name: cube
      shape: box
      size:
      - 0.05
      - 0.05
      - 0.05
      mass: 0.1
      position:
      - 0.2
      - 0.6
      - 0.025
      approach:
      - 0
      - 0
      - -1
  states:
  - name: grasp
    type: grasp
    object: cube
  - name: lift
    type: transport
    movement: guarded
    object: cube
    path:
    - position:
      - 0.2
      - 0.6
      - 0.2
    force_threshold: 500
  - name: down
    type: place
    object: cube
    force_threshold: 0.01
  - name: done
    type: success
  - name: fail
    type: failure
  transitions:
  - origin: grasp
    destination: lift
    events:
    - success
  - origin: lift
    destination: down
    events:
    - success
  - origin: down
    destination: done
    events:
    - success
  - origin: grasp
    destination: fail
    events:
    - timeout:
        duration: 10
  - origin: lift
    destination: fail
    events:
    - timeout:
        duration: 10
  - origin: down
    destination: fail
    events:
    - timeout:
        duration: 10
