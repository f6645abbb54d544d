-- MIMIC support for Neovim 0.11+: registers the mimic-ls language server with
-- the built-in client (vim.lsp.config / vim.lsp.enable) for programs (`mimic`)
-- and expression files (`mimic_xpr`), and adds commands.
--
--   require('mimic').setup({
--     cmd = { 'mimic-ls', '--stdio' },  -- or { '/path/to/mimic-ls', '--stdio' }
--     -- Overrides of the project's mimic.toml, each sent only when set:
--     profile = nil,                    -- 'arkit', or a profile file 'faces/studio.toml'
--     rate = nil,                       -- frames per second (the project's, else 60)
--     tolerance = nil,                  -- thinning tolerance (the project's, else 1e-6)
--     max_samples = nil,                -- the sample limit (E0601)
--     defines = nil,                    -- { blink = 0.15 }: constants for value=NAME
--     -- What programs may read (spec §4), and the diagnostics' links, each sent only when set:
--     root = nil,                       -- the project root, relative to the workspace folder
--     allow_read = nil,                 -- { '/srv/faces' }: folders readable besides the root
--     max_file_bytes = nil,             -- the largest file read (the server's 16 MiB)
--     docs_url = nil,                   -- 'https://example.org/mimic/{code}.html'
--     inlay_hints = true,               -- mimic.inlayHints.enable (also turns them on in the buffer)
--     codelens = true,                  -- refresh code lenses on attach, save and leaving insert mode
--   })
--
-- Writing a `*.xpr` or `mimic.toml` buffer tells the server
-- (workspace/didChangeWatchedFiles), as a file watcher would: Neovim has
-- no watcher of its own on Linux.
--
-- Commands (in *.mimic buffers):
--   :MimicCompile [json|csv|livelink|gltf] [output]  tracks in a new buffer, or
--                                      written to `output` (gltf: NAME.glb by default)
--   :MimicPlot                         curves as SVG, written to a temp file and opened
--   :MimicPreview                      the live preview in the browser (lua/mimic/preview.lua)
local M = {}

M.defaults = {
  cmd = { 'mimic-ls', '--stdio' },
  filetypes = { 'mimic', 'mimic_xpr' },
  root_markers = { 'mimic.toml', '.git' },
  -- profile, rate, tolerance, max_samples, defines, root, allow_read,
  -- max_file_bytes, docs_url: nil (not sent).
  inlay_hints = true,
  codelens = true,
  on_attach = nil,
}

M.install_hint = 'cargo install --path crates/mimic-ls'

--- The `mimic` settings section, as the server receives it: only the
--- overrides that are set (any value the server receives overrides the
--- project's mimic.toml), and `inlayHints`.
---@return table
function M.settings(opts)
  local mimic = { inlayHints = { enable = opts.inlay_hints } }
  if opts.profile ~= nil and opts.profile ~= '' then
    mimic.profile = opts.profile
  end
  mimic.rate = opts.rate
  mimic.tolerance = opts.tolerance
  mimic.maxSamples = opts.max_samples
  if type(opts.defines) == 'table' and next(opts.defines) ~= nil then
    mimic.defines = opts.defines
  end
  if type(opts.root) == 'string' and vim.trim(opts.root) ~= '' then
    mimic.root = vim.trim(opts.root)
  end
  if type(opts.allow_read) == 'table' then
    local folders = {}
    for _, folder in ipairs(opts.allow_read) do
      if type(folder) == 'string' and vim.trim(folder) ~= '' then
        table.insert(folders, vim.trim(folder))
      end
    end
    if #folders > 0 then
      mimic.allowRead = folders
    end
  end
  mimic.maxFileBytes = opts.max_file_bytes
  if type(opts.docs_url) == 'string' and vim.trim(opts.docs_url) ~= '' then
    mimic.docsUrl = vim.trim(opts.docs_url)
  end
  return { mimic = mimic }
end

--- FileChangeType.Changed of workspace/didChangeWatchedFiles.
M.FILE_CHANGED = 2

--- Tells every running mimic-ls client that `path` changed on disk, unless
--- the client watches files itself (dynamic registration). Returns the
--- clients notified.
function M.notify_written(path)
  local uri = vim.uri_from_fname(vim.fs.normalize(vim.fn.fnamemodify(path, ':p')))
  local notified = {}
  for _, client in ipairs(vim.lsp.get_clients({ name = 'mimic_ls' })) do
    local watches = vim.tbl_get(client.capabilities or {}, 'workspace', 'didChangeWatchedFiles', 'dynamicRegistration')
    if not watches and not client:is_stopped() then
      client:notify('workspace/didChangeWatchedFiles', { changes = { { uri = uri, type = M.FILE_CHANGED } } })
      table.insert(notified, client)
    end
  end
  return notified
end

local function notify(msg, level)
  vim.notify('mimic: ' .. msg, level or vim.log.levels.INFO)
end

--- The mimic-ls client attached to `bufnr`, if any.
function M.client(bufnr)
  return vim.lsp.get_clients({ bufnr = bufnr or 0, name = 'mimic_ls' })[1]
end

--- workspace/executeCommand on the buffer's client; `on_result(result)` on success.
function M.execute(bufnr, command, args, on_result)
  local client = M.client(bufnr)
  if not client then
    notify('mimic-ls is not running for this buffer (install it: ' .. M.install_hint .. ')', vim.log.levels.ERROR)
    return
  end
  client:request('workspace/executeCommand', { command = command, arguments = { args } }, function(err, result)
    if err then
      notify(command .. ' failed: ' .. (err.message or vim.inspect(err)), vim.log.levels.ERROR)
      return
    end
    on_result(result or {})
  end, bufnr)
end

--- Runs mimic.compile; the tracks open in a new scratch buffer (or are written
--- to `output`). `done(bufnr_or_path)` is called at the end (for tests).
function M.compile(bufnr, format, output, done)
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  format = format or 'json'
  local filetypes = { json = 'json', csv = 'csv', livelink = 'csv', gltf = 'json' }
  if not filetypes[format] then
    notify('format must be json, csv, livelink or gltf, not ' .. format, vim.log.levels.ERROR)
    return
  end
  if format == 'gltf' and (output == nil or output == '') then
    -- A glTF goes to a file (a .glb is binary): beside the program by default.
    output = vim.fn.fnamemodify(vim.api.nvim_buf_get_name(bufnr), ':p:r') .. '.glb'
  end
  local args = { uri = vim.uri_from_bufnr(bufnr), format = format }
  if output and output ~= '' then
    args.output = vim.fn.fnamemodify(output, ':p')
  end
  M.execute(bufnr, 'mimic.compile', args, function(result)
    if result.written then
      notify('tracks written to ' .. result.written)
      if done then
        done(result.written)
      end
    elseif type(result.text) == 'string' then
      local name = vim.api.nvim_buf_get_name(bufnr)
      local out = vim.api.nvim_create_buf(true, true)
      vim.api.nvim_buf_set_lines(out, 0, -1, false, vim.split(result.text, '\r?\n'))
      pcall(vim.api.nvim_buf_set_name, out, vim.fn.fnamemodify(name, ':t:r') .. '.tracks.' .. format)
      vim.bo[out].filetype = filetypes[format]
      vim.bo[out].modified = false
      vim.cmd('vsplit')
      vim.api.nvim_win_set_buf(0, out)
      if done then
        done(out)
      end
    else
      notify('unexpected mimic.compile result: ' .. vim.inspect(result), vim.log.levels.ERROR)
    end
  end)
end

--- Runs mimic.plot and opens the SVG (vim.ui.open), unless `done(path)` is given.
function M.plot(bufnr, done)
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  M.execute(bufnr, 'mimic.plot', { uri = vim.uri_from_bufnr(bufnr) }, function(result)
    if type(result.svg) ~= 'string' then
      notify('unexpected mimic.plot result: ' .. vim.inspect(result), vim.log.levels.ERROR)
      return
    end
    local path = vim.fn.tempname() .. '.svg'
    vim.fn.writefile(vim.split(result.svg, '\n'), path)
    if done then
      done(path)
    else
      notify('curves: ' .. path)
      vim.ui.open(path)
    end
  end)
end

local function buffer_commands(bufnr)
  vim.api.nvim_buf_create_user_command(bufnr, 'MimicCompile', function(c)
    M.compile(bufnr, c.fargs[1], c.fargs[2])
  end, {
    nargs = '*',
    complete = function(_, line)
      if #vim.split(line, '%s+') <= 2 then
        return { 'json', 'csv', 'livelink', 'gltf' }
      end
      return vim.fn.getcompletion('', 'file')
    end,
    desc = 'MIMIC: compile to JSON, CSV, a Live Link Face take or a glTF',
  })
  vim.api.nvim_buf_create_user_command(bufnr, 'MimicPlot', function()
    M.plot(bufnr)
  end, { desc = 'MIMIC: show the curves (SVG)' })
  vim.api.nvim_buf_create_user_command(bufnr, 'MimicPreview', function()
    require('mimic.preview').open(bufnr)
  end, { desc = 'MIMIC: open the live preview in the browser' })
end

function M.setup(opts)
  opts = vim.tbl_deep_extend('force', M.defaults, opts or {})
  M.options = opts

  local exe = opts.cmd[1]
  if vim.fn.executable(exe) ~= 1 then
    notify(
      ('language server %q not found: install it with `%s` or set cmd in setup()'):format(exe, M.install_hint),
      vim.log.levels.WARN
    )
  end

  local settings = M.settings(opts)
  -- Assigned, not merged (`vim.lsp.config(name, cfg)` would deep-merge into
  -- an earlier setup's config and keep the overrides it set).
  vim.lsp.config.mimic_ls = {
    cmd = opts.cmd,
    filetypes = opts.filetypes,
    root_markers = opts.root_markers,
    settings = settings,
    -- Same shape as the VS Code extension sends: { mimic = { ... } }.
    init_options = settings,
    on_attach = function(client, bufnr)
      if vim.bo[bufnr].filetype ~= 'mimic' then
        -- An expression file: diagnostics and tokens; no program commands.
        if opts.on_attach then
          opts.on_attach(client, bufnr)
        end
        return
      end
      buffer_commands(bufnr)
      if opts.inlay_hints and client:supports_method('textDocument/inlayHint') then
        vim.lsp.inlay_hint.enable(true, { bufnr = bufnr })
      end
      if opts.codelens and client:supports_method('textDocument/codeLens') then
        vim.lsp.codelens.refresh({ bufnr = bufnr })
        vim.api.nvim_create_autocmd({ 'BufWritePost', 'InsertLeave' }, {
          buffer = bufnr,
          group = vim.api.nvim_create_augroup('mimic_codelens_' .. bufnr, { clear = true }),
          callback = function()
            vim.lsp.codelens.refresh({ bufnr = bufnr })
          end,
        })
      end
      if opts.on_attach then
        opts.on_attach(client, bufnr)
      end
    end,
  }
  -- The code lens on `main` runs mimic.preview: open the preview in the
  -- browser (as :MimicPreview) instead of only showing the server's URL.
  vim.lsp.commands['mimic.preview'] = function(command, ctx)
    local arg = command.arguments and command.arguments[1]
    local uri = type(arg) == 'table' and arg.uri or arg
    local bufnr = type(uri) == 'string' and vim.uri_to_bufnr(uri) or ctx.bufnr
    require('mimic.preview').open(bufnr)
  end
  vim.lsp.enable('mimic_ls')
  vim.api.nvim_create_autocmd('BufWritePost', {
    group = vim.api.nvim_create_augroup('mimic_watched_files', { clear = true }),
    pattern = { '*.xpr', 'mimic.toml' },
    callback = function(ev)
      M.notify_written(ev.match)
    end,
    desc = 'MIMIC: tell mimic-ls that an expression or project file was written',
  })
end

return M
