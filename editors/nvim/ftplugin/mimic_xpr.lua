-- Buffer settings for MIMIC expression files (NAME NUMBER per line).
-- Vim also sources ftplugin/{ft}_*.lua for filetype `mimic`, so check first.
if vim.bo.filetype ~= 'mimic_xpr' then
  return
end
vim.bo.commentstring = '# %s'
vim.bo.comments = ':#,://'
vim.b.undo_ftplugin = 'setl cms< com<'
