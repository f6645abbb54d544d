; Helix rainbow brackets (`editor.rainbow-brackets = true`).
[
  (sequence)
  (parallel)
  (parameters)
  (keyframes)
] @rainbow.scope

[
  "{"
  "}"
  "["
  "]"
  "<"
  ">"
  "("
  ")"
] @rainbow.bracket
