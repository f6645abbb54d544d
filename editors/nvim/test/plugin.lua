-- Tests of the Neovim plugin that need no language server:
--   nvim --headless -u NONE -l editors/nvim/test/plugin.lua [path/to/mimic.so]
-- ftdetect, the fallback Vim syntax, the indentexpr, setup() -> vim.lsp.config,
-- and, when the compiled tree-sitter parser is given, the queries of
-- editors/nvim/queries/mimic (parsed by Neovim's own query engine) and the
-- captures they give. Exits non-zero on any failure.

local here = vim.fs.dirname(vim.fs.normalize(debug.getinfo(1, 'S').source:sub(2)))
local plugin = vim.fs.dirname(here)
local repo = vim.fs.dirname(vim.fs.dirname(plugin))
local parser_path = arg[1]

vim.opt.runtimepath:prepend(plugin)
vim.cmd('filetype plugin indent on')
vim.cmd('syntax on')

local function say(msg)
  io.stdout:write(msg, '\n')
end

-- Plugin messages on their own lines, not mixed into the report.
local notified = {}
vim.notify = function(msg)
  table.insert(notified, msg)
  say('     (notify) ' .. msg)
end

local passed, failed = 0, 0
local function test(name, fn)
  local ok, err = pcall(fn)
  if ok then
    passed = passed + 1
    say('ok   ' .. name)
  else
    failed = failed + 1
    say('FAIL ' .. name .. ': ' .. tostring(err))
  end
end

local function eq(actual, expected, what)
  if not vim.deep_equal(actual, expected) then
    error(('%s: expected %s, got %s'):format(what or 'value', vim.inspect(expected), vim.inspect(actual)), 2)
  end
end

local tmp = vim.fn.tempname()
vim.fn.mkdir(tmp, 'p')

local sample = {
  '// sample',
  'defxpr smile "smile.xpr";',
  'def blink { eyelid <in=0.1, bogus=2, value=LEVEL>; }',
  'main <sin> {',
  '  [',
  '    sin (0 1; 0.5 1;)',
  '    blink;',
  '  ]',
  '}',
}

--- (row, col) 1-based line and 0-based byte column of the n-th `needle` in line `row`.
local function pos(row, needle, n)
  local start = 0
  for _ = 1, n or 1 do
    start = assert(sample[row]:find(needle, start + 1, true), needle .. ' not in line ' .. row)
  end
  return row, start - 1
end

local function open(name, lines)
  local path = tmp .. '/' .. name
  vim.fn.writefile(lines, path)
  vim.cmd('edit ' .. vim.fn.fnameescape(path))
  return vim.api.nvim_get_current_buf()
end

test('ftdetect: .mimic and .xpr', function()
  open('a.mimic', sample)
  eq(vim.bo.filetype, 'mimic', '.mimic filetype')
  eq(vim.bo.commentstring, '// %s', 'commentstring')
  open('smile.xpr', { 'jaw 0.5' })
  eq(vim.bo.filetype, 'mimic_xpr', '.xpr filetype')
  eq(vim.bo.commentstring, '# %s', 'xpr commentstring')
end)

test('fallback Vim syntax groups', function()
  local buf = open('syn.mimic', sample)
  vim.treesitter.stop(buf) -- in case a parser is installed system-wide
  vim.bo[buf].syntax = 'mimic'
  local function group(row, needle, n)
    local r, c = pos(row, needle, n)
    return vim.fn.synIDattr(vim.fn.synID(r, c + 1, 1), 'name')
  end
  eq(group(1, 'sample'), 'mimicLineComment', 'comment')
  eq(group(2, 'defxpr'), 'mimicDefine', 'defxpr')
  eq(group(2, 'smile'), 'mimicDefName', 'defxpr name')
  eq(group(2, '"smile'), 'mimicString', 'string')
  eq(group(3, 'blink'), 'mimicDefName', 'def name')
  eq(group(3, 'eyelid'), 'mimicAction', 'action')
  eq(group(3, 'in='), 'mimicParam', 'parameter in')
  eq(group(3, '0.1'), 'mimicNumber', 'parameter number')
  eq(group(3, 'bogus'), 'mimicUnknownParam', 'unknown parameter')
  eq(group(3, 'LEVEL'), 'mimicConstant', 'symbolic value')
  eq(group(4, 'main'), 'mimicKeyword', 'main')
  eq(group(4, 'sin'), 'mimicShape', 'shape in < >')
  eq(group(6, 'sin'), 'mimicAction', 'sin as an action')
  eq(group(6, '0'), 'mimicNumber', 'keyframe time')
  eq(group(6, '0.5'), 'mimicValueNumber', 'keyframe value')
end)

test('fallback Vim syntax for .xpr', function()
  local buf = open('x.xpr', { '# c', 'jaw 0.5 // c', '9x 1' })
  vim.bo[buf].syntax = 'mimic_xpr'
  local function group(r, c)
    return vim.fn.synIDattr(vim.fn.synID(r, c, 1), 'name')
  end
  eq(group(1, 1), 'mimicXprComment', 'comment')
  eq(group(2, 1), 'mimicXprName', 'name')
  eq(group(2, 5), 'mimicXprNumber', 'number')
  eq(group(2, 9), 'mimicXprComment', 'trailing comment')
  eq(group(3, 1), 'mimicXprError', 'malformed line')
end)

test('indentexpr', function()
  local lines = { 'main {', '[', 'jaw <in=1,', 'out=2>;', ']', '}' }
  local buf = open('indent.mimic', lines)
  vim.bo[buf].shiftwidth = 2
  vim.cmd('silent normal! gg=G')
  eq(vim.api.nvim_buf_get_lines(buf, 0, -1, false), {
    'main {',
    '  [',
    '    jaw <in=1,',
    '      out=2>;',
    '  ]',
    '}',
  }, 'reindented buffer')
end)

test('setup() registers mimic_ls with the 0.11 API', function()
  local mimic = require('mimic')
  mimic.setup({
    rate = 30,
    profile = 'arkit',
    tolerance = 0.001,
    max_samples = 5000,
    defines = { blink = 0.15 },
    root = ' .. ',
    allow_read = { '/srv/faces', ' ', '../shared' },
    max_file_bytes = 1048576,
    docs_url = 'https://example.org/mimic/{code}.html',
    inlay_hints = false,
    cmd = { 'mimic-ls-missing', '--stdio' },
  })
  assert(notified[#notified]:find('cargo install --path crates/mimic-ls', 1, true), 'no install hint for a missing server')
  local cfg = vim.lsp.config.mimic_ls
  eq(cfg.cmd, { 'mimic-ls-missing', '--stdio' }, 'cmd')
  eq(cfg.filetypes, { 'mimic', 'mimic_xpr' }, 'filetypes: programs and expression files')
  eq(cfg.root_markers, { 'mimic.toml', '.git' }, 'root_markers')
  local expected = {
    mimic = {
      profile = 'arkit',
      rate = 30,
      tolerance = 0.001,
      maxSamples = 5000,
      defines = { blink = 0.15 },
      root = '..',
      allowRead = { '/srv/faces', '../shared' },
      maxFileBytes = 1048576,
      docsUrl = 'https://example.org/mimic/{code}.html',
      inlayHints = { enable = false },
    },
  }
  eq(cfg.settings, expected, 'settings')
  eq(cfg.init_options, expected, 'init_options')
  eq(vim.lsp.is_enabled('mimic_ls'), true, 'enabled')
  mimic.setup({})
  eq(vim.lsp.config.mimic_ls.cmd, { 'mimic-ls', '--stdio' }, 'default cmd')
  -- Nothing set, nothing sent: the project's mimic.toml applies.
  eq(vim.lsp.config.mimic_ls.settings, { mimic = { inlayHints = { enable = true } } }, 'default settings')
  eq(vim.json.encode(vim.lsp.config.mimic_ls.init_options), '{"mimic":{"inlayHints":{"enable":true}}}', 'default init_options')
  mimic.setup({ profile = '', defines = {} })
  eq(vim.lsp.config.mimic_ls.settings, { mimic = { inlayHints = { enable = true } } }, 'empty profile and defines')
  mimic.setup({ root = '  ', allow_read = { '', ' ' }, docs_url = '' })
  eq(vim.lsp.config.mimic_ls.settings, { mimic = { inlayHints = { enable = true } } }, 'blank root, allow_read and docs_url')
  mimic.setup({ allow_read = {} })
  eq(vim.lsp.config.mimic_ls.settings, { mimic = { inlayHints = { enable = true } } }, 'empty allow_read')
  -- Each one alone is sent alone.
  local one = {
    { { root = 'faces' }, { root = 'faces' } },
    { { allow_read = { '/srv/faces' } }, { allowRead = { '/srv/faces' } } },
    { { max_file_bytes = 1 }, { maxFileBytes = 1 } },
    { { docs_url = 'https://example.org/codes/' }, { docsUrl = 'https://example.org/codes/' } },
  }
  for _, case in ipairs(one) do
    mimic.setup(case[1])
    local sent = vim.tbl_extend('force', { inlayHints = { enable = true } }, case[2])
    eq(vim.lsp.config.mimic_ls.settings, { mimic = sent }, vim.inspect(case[1]))
  end
  local autocmds = vim.api.nvim_get_autocmds({ group = 'mimic_watched_files', event = 'BufWritePost' })
  local patterns = {}
  for _, a in ipairs(autocmds) do
    table.insert(patterns, a.pattern)
  end
  table.sort(patterns)
  eq(patterns, { '*.xpr', 'mimic.toml' }, 'written .xpr and mimic.toml are reported to the server')
  vim.lsp.enable('mimic_ls', false)
end)

if parser_path and parser_path ~= '' then
  test('tree-sitter: queries parse and capture the expected names', function()
    assert(vim.treesitter.language.add('mimic', { path = parser_path }), 'cannot load ' .. parser_path)
    for _, q in ipairs({ 'highlights', 'folds', 'indents', 'textobjects', 'locals' }) do
      local query = vim.treesitter.query.get('mimic', q)
      assert(query, q .. '.scm not found on the runtimepath')
      local file = vim.treesitter.query.get_files('mimic', q)[1]
      assert(file:find(plugin, 1, true), q .. ' query comes from ' .. file)
    end
    local buf = open('ts.mimic', sample)
    vim.treesitter.start(buf, 'mimic')
    local tree = vim.treesitter.get_parser(buf, 'mimic'):parse()[1]
    eq(tree:root():has_error(), false, 'tree has errors')
    local function caps(row, needle, n)
      local r, c = pos(row, needle, n)
      local names = {}
      for _, cap in ipairs(vim.treesitter.get_captures_at_pos(buf, r - 1, c)) do
        if cap.lang == 'mimic' then
          table.insert(names, cap.capture)
        end
      end
      return names
    end
    eq(caps(1, 'sample'), { 'comment' }, 'comment')
    eq(caps(2, 'defxpr'), { 'keyword.function' }, 'defxpr')
    eq(caps(2, 'smile'), { 'function' }, 'defxpr name')
    eq(caps(2, 'smile.xpr'), { 'string' }, 'string')
    eq(caps(3, 'eyelid'), { 'variable.member' }, 'action')
    eq(caps(3, 'in='), { 'variable.parameter' }, 'parameter in')
    eq(caps(3, '0.1'), { 'number' }, 'number')
    eq(caps(3, 'bogus'), { 'variable' }, 'unknown parameter')
    eq(caps(3, 'LEVEL'), { 'constant' }, 'symbolic value')
    eq(caps(4, 'main'), { 'keyword' }, 'main')
    eq(caps(4, 'sin'), { 'variable.parameter.builtin' }, 'shape')
    eq(caps(6, 'sin'), { 'variable.member' }, 'sin as an action')
    eq(caps(6, '0.5'), { 'number' }, 'keyframe value')
    eq(caps(6, ';'), { 'punctuation.delimiter' }, 'semicolon')
    -- Folds: the lines inside `main { ... }` fold.
    vim.wo.foldmethod = 'expr'
    vim.wo.foldexpr = 'v:lua.vim.treesitter.foldexpr()'
    vim.cmd('normal! zx')
    assert(vim.fn.foldlevel(6) >= 2, 'line 6 fold level ' .. vim.fn.foldlevel(6))
  end)
else
  say('SKIP tree-sitter checks: no parser path given')
end

say(('nvim plugin: %d passed, %d failed'):format(passed, failed))
vim.fn.delete(tmp, 'rf')
os.exit(failed == 0 and 0 or 1)
