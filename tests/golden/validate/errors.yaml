statemachine:
  initial: start
  states:
    - name: approach
      type: move
      movement: guarded
      speed: 0.1
      path:
        - position: [0.2, 0.6]
    - name: grasp_it
      type: grasp
    - name: done
      type: success
  transitions:
    - origin: approach
      destination: grasp_it
      events: [success]
    - origin: grasp_it
      destination: done
      events: [success, grasp_stable, {timeout: {duration: 4}}]
    - origin: grasp_it
      destination: done
      events: [grasp_stabel]
