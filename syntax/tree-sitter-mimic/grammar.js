/**
 * @file Tree-sitter grammar for MIMIC, a language for facial animation.
 * @license MIT OR Apache-2.0
 *
 * Follows sections 1 and 2 of the language spec (shared/spec/mimic-language.md).
 * It is deliberately a little more permissive than the spec where the compiler
 * reports a *semantic* error rather than a syntax error, so that such programs
 * still get a clean tree (and good highlighting) in the editor:
 *   - empty groups `{ }` / `[ ]` and empty parameter lists `< >`;
 *   - definitions after `main`, several `main`s, or none (an empty file);
 *   - parameters on `def` bodies;
 *   - an unquoted file name after `defxpr` (node `unquoted_path`);
 *   - an unterminated block comment runs to the end of the file.
 * Everything else that is not in the spec (a missing `;`, `>` or `}`, a stray
 * token) is left to tree-sitter's error recovery (ERROR / MISSING nodes).
 */

/// <reference types="tree-sitter-cli/dsl" />
// @ts-check

module.exports = grammar({
  name: 'mimic',

  extras: $ => [/\s/, $.line_comment, $.block_comment],

  // Keywords are extracted from `identifier`, so `mainly` is a name, not `main`.
  word: $ => $.identifier,

  rules: {
    source_file: $ => repeat(choice(
      $.macro_definition,
      $.expression_definition,
      $.main,
    )),

    // def NAME group
    macro_definition: $ => seq(
      'def',
      field('name', $.identifier),
      field('body', $._group),
    ),

    // defxpr NAME "file.xpr" [;]
    expression_definition: $ => seq(
      'defxpr',
      field('name', $.identifier),
      field('file', choice($.string, $.unquoted_path)),
      optional(';'),
    ),

    // main [params] group — the parameters belong to the group node.
    main: $ => seq('main', field('body', $._group)),

    _group: $ => choice($.sequence, $.parallel),

    // A group carries its own optional `< >` (spec: `[ params ] group`).
    sequence: $ => seq(
      optional(field('parameters', $.parameters)),
      '{',
      repeat($._action),
      '}',
    ),

    parallel: $ => seq(
      optional(field('parameters', $.parameters)),
      '[',
      repeat($._action),
      ']',
    ),

    _action: $ => choice($.action, $.keyframe_action, $._group),

    // P <...>;  — a fade, an oscillation, or a use of a def/defxpr name.
    action: $ => seq(
      field('name', $.identifier),
      optional(field('parameters', $.parameters)),
      ';',
    ),

    // P <...> ( t1 t2 ... ; v1 v2 ... ; )
    keyframe_action: $ => seq(
      field('name', $.identifier),
      optional(field('parameters', $.parameters)),
      field('keyframes', $.keyframes),
    ),

    keyframes: $ => seq(
      '(',
      optional(field('times', $.times)),
      ';',
      optional(field('values', $.values)),
      ';',
      ')',
    ),

    times: $ => repeat1($.number),
    values: $ => repeat1($.number),

    parameters: $ => seq(
      '<',
      optional(seq($.parameter, repeat(seq(',', $.parameter)))),
      '>',
    ),

    // Parameter names are contextual (plain identifiers); the highlight query
    // singles out the known ones (`left`, `in`, `sin` ...).
    parameter: $ => seq(
      field('name', $.identifier),
      optional(seq('=', field('value', choice($.number, $.identifier)))),
    ),

    identifier: _ => /[A-Za-z_][A-Za-z0-9_]*/,

    number: _ => /[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?/,

    // One line; only \" and \\ are escapes. Anything else after a backslash,
    // or a line end before the closing quote, is a syntax error.
    string: $ => seq(
      '"',
      repeat(choice($.string_content, $.escape_sequence)),
      token.immediate('"'),
    ),
    string_content: _ => token.immediate(prec(1, /[^"\\\r\n]+/)),
    escape_sequence: _ => token.immediate(/\\["\\]/),

    // `defxpr x smile.xpr` is an error for the compiler ("quote the file
    // name"); accepting it here keeps the rest of the tree intact. It must
    // hold a `.`, `/` or `\` so that a missing file name before `main` does
    // not turn `main` into a path.
    unquoted_path: _ => /[A-Za-z0-9_~+-]*[.\/\\][^\s";{}\[\]<>(),=]*/,

    line_comment: _ => token(seq('//', /[^\r\n]*/)),

    // Not nested. The closing `*/` is optional so that an unterminated comment
    // covers the rest of the file (as the spec's lexer does) instead of
    // turning it into an ERROR.
    block_comment: _ => token(seq(
      '/*',
      /([^*]|\*+[^*/])*/,
      optional(/\*+\/?/),
    )),
  },
});
