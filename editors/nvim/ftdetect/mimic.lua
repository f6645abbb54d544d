-- *.mimic -> filetype mimic; *.xpr (MIMIC expression files) -> mimic_xpr.
vim.filetype.add({
  extension = {
    mimic = 'mimic',
    xpr = 'mimic_xpr',
  },
})
