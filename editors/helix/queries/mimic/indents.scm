; Helix indents: inside a group, keyframe list or parameter list is one level
; deeper; a line starting with the closing bracket is not.
[
  (sequence)
  (parallel)
  (keyframes)
  (parameters)
] @indent

[
  "}"
  "]"
  ")"
  ">"
] @outdent
