# A timeout and a hardware failure routed to different failure states: when both hold, the
# hardware failure wins (docs/DESIGN.md, "Runner notes").
statemachine:
  name: timeout_or_hardware
  states:
    - {name: reach, type: move, movement: guarded, velocity: 0.02,
       path: [{position: [0.2, 0.5, 0.2]}]}
    - {name: done, type: success}
    - {name: timed_out, type: failure}
    - {name: broken, type: failure}
  transitions:
    - {origin: reach, destination: done, events: [success]}
    - {origin: reach, destination: timed_out, events: [{timeout: {duration: 0.5}}]}
    - {origin: reach, destination: broken, events: [hardware_failure]}
