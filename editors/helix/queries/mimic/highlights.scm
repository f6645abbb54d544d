; Helix highlights for MIMIC: the rules of
; syntax/tree-sitter-mimic/queries/highlights.scm with Helix's scope names.
; No two patterns capture the same node, so pattern order does not matter.

"main" @keyword
[
  "def"
  "defxpr"
] @keyword.function

(macro_definition
  name: (identifier) @function)
(expression_definition
  name: (identifier) @function)

; Actions: an animation parameter, or a use of a def/defxpr name.
(action
  name: (identifier) @variable.other.member)
(keyframe_action
  name: (identifier) @variable.other.member)

; Parameter names are contextual: only these names, and only inside `< >`.
(parameter
  name: (identifier) @variable.parameter
  (#any-of? @variable.parameter
    "left" "right" "in" "hold" "out" "value" "connect" "duration" "freq"
    "period" "min" "max"))
(parameter
  name: (identifier) @variable.builtin
  (#any-of? @variable.builtin
    "linear" "sin" "log" "exp" "add" "average" "overwrite"))
(parameter
  name: (identifier) @variable
  (#not-any-of? @variable
    "left" "right" "in" "hold" "out" "value" "connect" "duration" "freq"
    "period" "min" "max" "linear" "sin" "log" "exp" "add" "average" "overwrite"))

(parameter
  value: (identifier) @constant)

(number) @constant.numeric

(string) @string
(unquoted_path) @string.special.path
(escape_sequence) @constant.character.escape

[
  (line_comment)
  (block_comment)
] @comment

"=" @operator

[
  "{"
  "}"
  "["
  "]"
  "<"
  ">"
  "("
  ")"
] @punctuation.bracket

[
  ","
  ";"
] @punctuation.delimiter
