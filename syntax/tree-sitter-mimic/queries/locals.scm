; Definitions and references, for "highlight uses of this macro" style features.
(source_file) @local.scope

(macro_definition
  name: (identifier) @local.definition.function)
(expression_definition
  name: (identifier) @local.definition.function)

(action
  name: (identifier) @local.reference)
