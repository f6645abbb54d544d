; Indentation (nvim-treesitter conventions): the inside of a group, of a
; keyframe list and of a parameter list is indented one level; the closing
; bracket goes back.
[
  (sequence)
  (parallel)
  (keyframes)
  (parameters)
] @indent.begin

[
  "}"
  "]"
  ")"
  ">"
] @indent.branch @indent.end

(block_comment) @indent.auto
