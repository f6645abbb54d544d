; Helix text objects: `mf`/`]f` a def or main, `ma`/`]a` a parameter,
; `mc`/`]c` a comment, `mt` an action ("test" slot unused; groups as class).
(macro_definition
  body: (_) @function.inside) @function.around
(main
  body: (_) @function.inside) @function.around

(sequence) @class.around
(parallel) @class.around

(parameter) @parameter.inside
(parameter) @parameter.around

[
  (action)
  (keyframe_action)
] @entry.around

(line_comment) @comment.inside
(line_comment)+ @comment.around
(block_comment) @comment.inside
(block_comment) @comment.around
