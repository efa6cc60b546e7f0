name: melfa
sensors: [unclosed
