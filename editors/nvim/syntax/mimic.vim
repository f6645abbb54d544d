" Vim syntax file (fallback when the tree-sitter parser is not installed)
" Language: MIMIC facial-animation language (*.mimic)
" The rules mirror syntax/mimic.tmLanguage.json: parameter names are only
" highlighted inside < >, the keyframe times and values differ.

if exists('b:current_syntax')
  finish
endif

syn case match

syn keyword mimicKeyword main
syn keyword mimicDefine def defxpr nextgroup=mimicDefName skipwhite skipempty
syn match mimicDefName '\h\w*' contained

syn match mimicAction '\h\w*'
syn match mimicNumber '[+-]\=\%(\d\+\%(\.\d*\)\=\|\.\d\+\)\%([eE][+-]\=\d\+\)\='
syn match mimicDelimiter '[;,]'
syn match mimicOperator '='

syn region mimicString start=+"+ skip=+\\[\\"]+ end=+"+ end=+$+ oneline contains=mimicEscape,mimicBadEscape
syn match mimicEscape +\\[\\"]+ contained
syn match mimicBadEscape +\\[^\\"]+ contained

syn keyword mimicTodo TODO FIXME XXX NOTE contained
syn match mimicLineComment '//.*$' contains=mimicTodo,@Spell
syn region mimicBlockComment start='/\*' end='\*/' contains=mimicTodo,@Spell

" < name[=value], ... >: contextual parameter names.
syn region mimicParams matchgroup=mimicBracket start='<' end='>' end='\ze[;{}\[\]()]'
      \ contains=mimicParam,mimicShape,mimicUnknownParam,mimicValue,mimicDelimiter,mimicLineComment,mimicBlockComment
syn match mimicUnknownParam '\h\w*' contained
syn keyword mimicParam left right in hold out value connect duration freq period min max contained
syn keyword mimicShape linear sin log exp add average overwrite contained
syn match mimicValue '=\s*\%(\h\w*\|[+-]\=\%(\d\+\%(\.\d*\)\=\|\.\d\+\)\%([eE][+-]\=\d\+\)\=\)'
      \ contained contains=mimicOperator,mimicConstant,mimicNumber
syn match mimicConstant '\h\w*' contained

" ( times ; values ; ): the times region ends before the first `;`, where the
" values region takes over (nextgroup) and runs to the `)`.
syn region mimicTimes matchgroup=mimicBracket start='(' end='\ze;' end='\ze)'
      \ contains=mimicNumber,mimicLineComment,mimicBlockComment nextgroup=mimicValues
syn region mimicValues matchgroup=mimicDelimiter start=';' matchgroup=mimicBracket end=')' contained
      \ contains=mimicValueNumber,mimicDelimiter,mimicLineComment,mimicBlockComment
syn match mimicValueNumber '[+-]\=\%(\d\+\%(\.\d*\)\=\|\.\d\+\)\%([eE][+-]\=\d\+\)\=' contained

syn match mimicBracket '[{}\[\]]'

hi def link mimicKeyword Keyword
hi def link mimicDefine Keyword
hi def link mimicDefName Function
hi def link mimicAction Identifier
hi def link mimicNumber Number
hi def link mimicValueNumber Float
hi def link mimicDelimiter Delimiter
hi def link mimicOperator Operator
hi def link mimicString String
hi def link mimicEscape SpecialChar
hi def link mimicBadEscape Error
hi def link mimicTodo Todo
hi def link mimicLineComment Comment
hi def link mimicBlockComment Comment
hi def link mimicParam Type
hi def link mimicShape Constant
hi def link mimicUnknownParam Normal
hi def link mimicConstant Constant
hi def link mimicBracket Delimiter

let b:current_syntax = 'mimic'
