; Highlights for MIMIC. Capture names follow the nvim-treesitter conventions
; (also understood by `tree-sitter highlight`); editors/helix/queries has the
; same rules with Helix's names. Later patterns win in Neovim, earlier ones in
; Helix and tree-sitter-highlight, so no two patterns here capture the same
; node: the results are the same everywhere.

; Keywords
"main" @keyword
[
  "def"
  "defxpr"
] @keyword.function

; Definitions: `def NAME`, `defxpr NAME`
(macro_definition
  name: (identifier) @function)
(expression_definition
  name: (identifier) @function)

; Actions: an animation parameter, or a use of a def/defxpr name.
(action
  name: (identifier) @variable.member)
(keyframe_action
  name: (identifier) @variable.member)

; Parameter names are contextual: only these names, and only inside `< >`.
(parameter
  name: (identifier) @variable.parameter
  (#any-of? @variable.parameter
    "left" "right" "in" "hold" "out" "value" "connect" "duration" "freq"
    "period" "min" "max"))
(parameter
  name: (identifier) @variable.parameter.builtin
  (#any-of? @variable.parameter.builtin
    "linear" "sin" "log" "exp" "add" "average" "overwrite"))
; An unknown name inside `< >` is a plain variable (the compiler reports it).
(parameter
  name: (identifier) @variable
  (#not-any-of? @variable
    "left" "right" "in" "hold" "out" "value" "connect" "duration" "freq"
    "period" "min" "max" "linear" "sin" "log" "exp" "add" "average" "overwrite"))

; `value=NAME`: a symbolic constant (--define / mimic.toml).
(parameter
  value: (identifier) @constant)

(number) @number

(string) @string
(unquoted_path) @string.special.path
(escape_sequence) @string.escape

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
