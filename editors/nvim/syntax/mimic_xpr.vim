" Vim syntax file
" Language: MIMIC expression files (*.xpr): one `NAME NUMBER` per line,
" `#` and `//` comments.

if exists('b:current_syntax')
  finish
endif

syn match mimicXprError '\S\+'
syn match mimicXprName '^\s*\h\w*' nextgroup=mimicXprNumber skipwhite
syn match mimicXprNumber '[+-]\=\%(\d\+\%(\.\d*\)\=\|\.\d\+\)\%([eE][+-]\=\d\+\)\=\ze\%(\s\|$\)' contained
syn match mimicXprComment '\%(#\|//\).*$'

hi def link mimicXprName Identifier
hi def link mimicXprNumber Number
hi def link mimicXprComment Comment
hi def link mimicXprError Error

let b:current_syntax = 'mimic_xpr'
