; Text objects (nvim-treesitter-textobjects conventions).
; A `def`/`main` is a "function", a group a "block", an action a "statement",
; a `name=value` a "parameter".
(macro_definition
  body: (_) @function.inner) @function.outer
(main
  body: (_) @function.inner) @function.outer

(sequence) @block.outer
(parallel) @block.outer

[
  (action)
  (keyframe_action)
] @statement.outer

(parameter) @parameter.inner
(parameter) @parameter.outer

(keyframes) @call.outer

[
  (line_comment)
  (block_comment)
] @comment.outer
