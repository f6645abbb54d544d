; Helix locals: def/defxpr names and their uses.
(source_file) @local.scope

(macro_definition
  name: (identifier) @local.definition.function)
(expression_definition
  name: (identifier) @local.definition.function)

(action
  name: (identifier) @local.reference)
