-- Bracket-counting indentation for MIMIC (used without nvim-treesitter's
-- indent module): one level per unclosed `{ [ ( <` on the previous line; a
-- line starting with a closing bracket goes back one level.
if vim.b.did_indent then
  return
end
vim.b.did_indent = true
vim.bo.indentexpr = "v:lua.require'mimic.indent'.indentexpr()"
vim.bo.indentkeys = '0},0],0),0>,!^F,o,O'
vim.b.undo_indent = 'setl inde< indk<'
