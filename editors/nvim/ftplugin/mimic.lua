-- Buffer settings for MIMIC programs.
vim.bo.commentstring = '// %s'
vim.bo.comments = 's1:/*,mb:*,ex:*/,://'
vim.bo.shiftwidth = 2
vim.bo.softtabstop = 2
vim.bo.expandtab = true
vim.opt_local.matchpairs:append('<:>')
vim.b.undo_ftplugin = 'setl cms< com< sw< sts< et< mps<'

-- Tree-sitter highlighting when the parser is installed (see docs/editors.md);
-- otherwise syntax/mimic.vim is used.
if vim.treesitter.language.add('mimic') then
  pcall(vim.treesitter.start)
end
