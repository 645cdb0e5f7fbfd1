" Vim syntax for faber (.fab): the same classes as the VS Code grammar
" (editors/vscode/syntaxes/faber.tmLanguage.json), for Neovim versions
" without semantic tokens (before 0.9) or without the server.
if exists('b:current_syntax')
  finish
endif

syn case match
syn iskeyword @,48-57,_

syn keyword faberTodo contained TODO FIXME XXX NOTE
syn match   faberLineComment "%.*$" contains=faberTodo,@Spell
syn region  faberBlockComment start="/\*" end="\*/" contains=faberTodo,@Spell

syn region  faberString start=+"+ skip=+\\.+ end=+"+ contains=faberEscape
syn region  faberQuoted start=+'+ skip=+\\.\|''+ end=+'+ contains=faberEscape
syn match   faberEscape contained "\\x\x\+\\\|\\\o\+\\\|\\."

syn match   faberNumber "\<0x\x\+\>"
syn match   faberNumber "\<0o\o\+\>"
syn match   faberNumber "\<0b[01]\+\>"
syn match   faberNumber "\<0'."
syn match   faberNumber "\<\d\+\(\.\d\+\)\=\([eE][+-]\=\d\+\)\=\>"

syn match   faberVariable "\<[A-Z_]\w*\>"

syn keyword faberItem module use sort object tool part behaviour action scene state demo learn hypothesis examples example problem
syn keyword faberPredKind structural spatial derived fluent
syn keyword faberKeyword tolerance match attached to at side angle across percent from default robot camera media then place tools success unexplained in as with where solve
syn keyword faberOperatorWord not is mod rem div rdiv xor
syn keyword faberConstant true fail false
syn match   faberField "\<\(pre\|add\|del\|does\|init\|goal\|hg\|hs\)\ze\s*:"

" Names after the keywords that define them.
syn match   faberDefName "\(\<\(structural\|spatial\|derived\|fluent\|behaviour\|action\)\s\+\)\@<=[a-z]\w*"
syn match   faberTypeName "\(\<\(sort\|tool\)\s\+\)\@<=[a-z]\w*"
syn match   faberModuleName "\(\<\(module\|use\)\s\+\)\@<=[a-z]\w*"
syn match   faberCall "\<[a-z]\w*\ze("

syn match   faberOperator ":-\|-->\|=>\|<:\|->\|\\+\|=\.\.\|=:=\|=\\=\|\\==\|\\=\|==\|=<\|<=\|>=\|\~=\|[<>=+*/^]"
syn match   faberEndDot "\.\ze\(\s\|%\|$\)"

hi def link faberTodo         Todo
hi def link faberLineComment  Comment
hi def link faberBlockComment Comment
hi def link faberString       String
hi def link faberQuoted       String
hi def link faberEscape       SpecialChar
hi def link faberNumber       Number
hi def link faberVariable     Identifier
hi def link faberItem         Keyword
hi def link faberPredKind     StorageClass
hi def link faberKeyword      Keyword
hi def link faberOperatorWord Operator
hi def link faberConstant     Constant
hi def link faberField        Label
hi def link faberDefName      Function
hi def link faberTypeName     Type
hi def link faberModuleName   Include
hi def link faberCall         Function
hi def link faberOperator     Operator
hi def link faberEndDot       Delimiter

let b:current_syntax = 'faber'
