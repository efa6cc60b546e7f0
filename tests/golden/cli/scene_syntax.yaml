objects: [unclosed
