-- End-to-end test of the Neovim integration against a real language server:
--   nvim --headless -u NONE -l editors/nvim/test/e2e.lua /path/to/mimic-ls
--
-- Opens a copy of examples/paper-table2.mimic with three definitions added
-- (`blink`, used twice, `broken`, which has an error, and the expression
-- `smile` of smile.xpr), beside a mimic.toml with `rate = 30`, through
-- require('mimic').setup() and checks, with plain LSP requests:
--   diagnostics   an error on the `broken` line with a code like E0123
--   hover         on the first `[`: "parallel" and "0 s → 132 s";
--                 on main's `{`: "sequence" and "0 s → 262 s"
--   code lens     at least one title containing "→", none on an action line,
--                 and the one on `main` runs mimic.preview (the plugin's
--                 handler of that command opens the preview); vim.lsp.codelens
--                 shows the lenses, and every lens command the server
--                 executes runs without error
--   quick fix     in a project with profile "paper", `jwa` is an error; the
--                 code action "… `jaw`" applied fixes the line and the error
--   rename        `blink` -> `wink` changes the definition and both uses
--   compile       :MimicCompile json (new buffer, at the rate of the project's
--                 mimic.toml: the plugin sends no rate) and csv (written to a file);
--                 the user command :MimicCompile itself; mimic.compile sent with
--                 no arguments at all (as Helix sends it) compiles the program
--                 last used
--   plot          mimic.plot returns an SVG
--   preview       :MimicPreview opens the page's URL (vim.ui.open) and sends
--                 the cursor as mimic/previewCursor
--   .xpr          the expression file's buffer attaches to the same client and
--                 gets its own diagnostics, edited and after :write; written
--                 while not attached, the plugin's didChangeWatchedFiles makes
--                 the server re-read it
--   mimic.toml    written with an unknown profile: E0701 in mimic.toml (with
--                 the program as a related location), none on the program;
--                 written back: the error goes
-- Prints one line per check and exits non-zero if any fails.

local server = arg[1]
local function say(msg)
  io.stdout:write(msg, '\n')
end
if not server or vim.fn.executable(server) ~= 1 then
  say('usage: nvim --headless -u NONE -l editors/nvim/test/e2e.lua /path/to/mimic-ls')
  say('not executable: ' .. tostring(server))
  os.exit(2)
end

vim.notify = function(msg)
  say('     (notify) ' .. msg)
end

local here = vim.fs.dirname(vim.fs.normalize(debug.getinfo(1, 'S').source:sub(2)))
local plugin = vim.fs.dirname(here)
local repo = vim.fs.dirname(vim.fs.dirname(plugin))
vim.opt.runtimepath:prepend(plugin)
vim.cmd('filetype plugin indent on')

local TIMEOUT = tonumber(vim.env.MIMIC_E2E_TIMEOUT_MS or '') or 20000
local passed, failed = 0, 0
local function check(name, fn)
  local ok, err = pcall(fn)
  if ok then
    passed = passed + 1
    say('ok   ' .. name)
  else
    failed = failed + 1
    say('FAIL ' .. name .. ': ' .. tostring(err))
  end
  return ok
end

local function finish()
  say(('nvim e2e (%s): %d passed, %d failed'):format(server, passed, failed))
  for _, c in ipairs(vim.lsp.get_clients()) do
    c:stop(true)
  end
  os.exit(failed == 0 and 0 or 1)
end

-- The program: the paper's Table 2 with two definitions in front and two uses
-- of `blink` inside parallels whose timing they do not change.
local lines = vim.fn.readfile(repo .. '/examples/paper-table2.mimic')
local program = {
  'def blink { eyelid_left <in=0.1,out=0.1,value=1>; }',
  'def broken { jaw <in=1,value=0.5,min=0>; }',
  'defxpr smile "smile.xpr";',
}
for _, l in ipairs(lines) do
  table.insert(program, l)
  if l:find('eyelid_right <min=0.325,max=0.375,period=5,sin>;', 1, true) then
    table.insert(program, '    blink;')
    table.insert(program, '    smile <in=0.1,out=0.1,value=1>;')
  elseif l:find('eyelid_right <min=0.345,max=0.365,freq=0.4,sin>;', 1, true) then
    table.insert(program, '    blink <left=1>;')
  end
end

local dir = vim.fn.tempname()
vim.fn.mkdir(dir .. '/.git', 'p') -- a root marker, so the server gets a workspace folder
local path = dir .. '/table2.mimic'
vim.fn.writefile(program, path)
local xpr_good = { '# a smile', 'jaw 0.2', 'eyelid_left 0.1' }
vim.fn.writefile(xpr_good, dir .. '/smile.xpr')
-- The project's rate: the editor's output must follow it (the plugin sends
-- no rate of its own).
local toml_good = { 'rate = 30' }
vim.fn.writefile(toml_good, dir .. '/mimic.toml')

--- 0-based (line, character) of the first `needle` at or after line `from`.
local function find(needle, from)
  local buf_lines = vim.api.nvim_buf_get_lines(0, 0, -1, false)
  for i = (from or 0) + 1, #buf_lines do
    local c = buf_lines[i]:find(needle, 1, true)
    if c then
      return i - 1, c - 1
    end
  end
  error('not found in the buffer: ' .. needle)
end

local mimic = require('mimic')
mimic.setup({ cmd = { server, '--stdio' }, codelens = false })
vim.cmd.edit(vim.fn.fnameescape(path))
local buf = vim.api.nvim_get_current_buf()
local uri = vim.uri_from_bufnr(buf)
local client

local started = check('filetype and server start', function()
  assert(vim.bo[buf].filetype == 'mimic', 'filetype is ' .. vim.bo[buf].filetype)
  assert(vim.wait(TIMEOUT, function()
    client = mimic.client(buf)
    return client ~= nil and client.initialized
  end, 50), 'mimic-ls did not attach within ' .. TIMEOUT .. ' ms')
end)
if not started then
  finish()
end

local function request(method, params)
  local resp, err = client:request_sync(method, params, TIMEOUT, buf)
  assert(resp, method .. ': ' .. tostring(err))
  assert(not resp.err, method .. ': ' .. vim.inspect(resp.err))
  return resp.result
end

local function hover_text(line, character)
  local result = request('textDocument/hover', {
    textDocument = { uri = uri },
    position = { line = line, character = character },
  })
  assert(result and result.contents, 'no hover at ' .. line .. ':' .. character)
  local c = result.contents
  local parts = {}
  for _, item in ipairs(vim.islist(c) and c or { c }) do
    table.insert(parts, type(item) == 'string' and item or item.value)
  end
  return table.concat(parts, '\n')
end

--- "A s → B s", allowing "0 s", "0.0 s", "0.000s".
local function has_span(text, a, b)
  local pat = '%f[%d.]' .. a .. '[%.0]*%s*s%s*→%s*' .. b .. '[%.0]*%s*s'
  return text:find(pat) ~= nil
end

check('diagnostics: an error with a code on the broken definition', function()
  local broken = find('def broken')
  local diags
  assert(vim.wait(TIMEOUT, function()
    diags = vim.diagnostic.get(buf, { severity = vim.diagnostic.severity.ERROR })
    return #diags > 0
  end, 50), 'no error diagnostics within ' .. TIMEOUT .. ' ms')
  local found = false
  for _, d in ipairs(diags) do
    say(('     %d:%d %s %s'):format(d.lnum + 1, d.col + 1, tostring(d.code), d.message))
    if d.lnum == broken and type(d.code) == 'string' and d.code:match('^E%d%d%d%d$') then
      found = true
    end
  end
  assert(found, 'no error with a code like E0123 on line ' .. (broken + 1))
end)

check('hover: parallel 0 s → 132 s', function()
  local main = find('main {')
  local line, col = find('[', main)
  local text = hover_text(line, col)
  assert(text:lower():find('parallel'), 'no "parallel" in hover: ' .. text)
  assert(has_span(text, '0', '132'), 'no "0 s → 132 s" in hover: ' .. text)
end)

check('hover: sequence 0 s → 262 s', function()
  local line, col = find('main {')
  local text = hover_text(line, col + 5)
  assert(text:lower():find('sequence'), 'no "sequence" in hover: ' .. text)
  assert(has_span(text, '0', '262'), 'no "0 s → 262 s" in hover: ' .. text)
end)

check('code lens titles with →', function()
  local lenses = request('textDocument/codeLens', { textDocument = { uri = uri } }) or {}
  assert(#lenses > 0, 'no code lenses')
  local titles = {}
  for _, lens in ipairs(lenses) do
    if not lens.command then
      lens = request('codeLens/resolve', lens)
    end
    if lens.command and lens.command.title:find('→') then
      table.insert(titles, lens.command.title)
    end
  end
  assert(#titles > 0, 'no code lens title contains →: ' .. vim.inspect(lenses))
  local on_main = vim.tbl_filter(function(l)
    return l.command and l.command.command == 'mimic.preview'
  end, lenses)
  assert(#on_main == 1, 'no lens runs mimic.preview: ' .. vim.inspect(lenses))
  assert(vim.lsp.commands['mimic.preview'] ~= nil, 'the plugin handles no mimic.preview lens')
  local action_line = find('eyelid_right <min=0.325')
  for _, lens in ipairs(lenses) do
    assert(lens.range.start.line ~= action_line, 'a lens on an action line: ' .. vim.inspect(lens))
  end
  say('     ' .. titles[1])
end)

local function count(word)
  local n = 0
  for _, l in ipairs(vim.api.nvim_buf_get_lines(buf, 0, -1, false)) do
    for _ in l:gmatch('%f[%w_]' .. word .. '%f[^%w_]') do
      n = n + 1
    end
  end
  return n
end

check('rename a def macro updates every use', function()
  assert(count('blink') == 3, 'expected blink 3 times before, found ' .. count('blink'))
  local line, col = find('def blink')
  local edit = request('textDocument/rename', {
    textDocument = { uri = uri },
    position = { line = line, character = col + 4 },
    newName = 'wink',
  })
  assert(edit, 'rename returned no edit')
  vim.lsp.util.apply_workspace_edit(edit, client.offset_encoding)
  assert(count('blink') == 0, count('blink') .. ' blink left after rename')
  assert(count('wink') == 3, 'expected wink 3 times, found ' .. count('wink'))
end)

check('quick fix: applying "… `jaw`" fixes `jwa`', function()
  local fixdir = vim.fn.tempname()
  vim.fn.mkdir(fixdir, 'p')
  vim.fn.writefile({ 'profile = "paper"' }, fixdir .. '/mimic.toml')
  vim.fn.writefile({ 'main { jwa <in=1,value=0.5>; }' }, fixdir .. '/fix.mimic')
  vim.cmd.edit(vim.fn.fnameescape(fixdir .. '/fix.mimic'))
  local fbuf = vim.api.nvim_get_current_buf()
  local fclient
  assert(vim.wait(TIMEOUT, function()
    fclient = mimic.client(fbuf)
    return fclient ~= nil and fclient.initialized
  end, 50), 'mimic-ls did not attach to fix.mimic')
  local diags
  assert(vim.wait(TIMEOUT, function()
    diags = vim.diagnostic.get(fbuf, { severity = vim.diagnostic.severity.ERROR })
    return #diags > 0
  end, 50), 'no error on `jwa`')
  local lsp_diags = vim.tbl_map(function(d)
    return d.user_data and d.user_data.lsp or d
  end, diags)
  local d = lsp_diags[1]
  local resp = assert(fclient:request_sync('textDocument/codeAction', {
    textDocument = { uri = vim.uri_from_bufnr(fbuf) },
    range = d.range,
    context = { diagnostics = lsp_diags, only = { 'quickfix' } },
  }, TIMEOUT, fbuf))
  assert(not resp.err, vim.inspect(resp.err))
  local chosen
  for _, action in ipairs(resp.result or {}) do
    if action.title:find('`jaw`', 1, true) and action.edit then
      chosen = action
      break
    end
  end
  assert(chosen, 'no quick fix to `jaw`: ' .. vim.inspect(resp.result))
  say('     ' .. chosen.title)
  vim.lsp.util.apply_workspace_edit(chosen.edit, fclient.offset_encoding)
  local line = vim.api.nvim_buf_get_lines(fbuf, 0, 1, false)[1]
  assert(line == 'main { jaw <in=1,value=0.5>; }', 'after the fix: ' .. line)
  assert(vim.wait(TIMEOUT, function()
    return #vim.diagnostic.get(fbuf, { severity = vim.diagnostic.severity.ERROR }) == 0
  end, 50), 'errors remain: ' .. vim.inspect(vim.diagnostic.get(fbuf)))
  vim.api.nvim_set_current_buf(buf)
  vim.api.nvim_buf_delete(fbuf, { force = true })
  fclient:stop(true)
  vim.fn.delete(fixdir, 'rf')
end)

-- Compile needs an error-free program: drop the broken definition.
local clean = check('removing the error clears the error diagnostics', function()
  local line = find('def broken')
  vim.api.nvim_buf_set_lines(buf, line, line + 1, false, {})
  assert(vim.wait(TIMEOUT, function()
    return #vim.diagnostic.get(buf, { severity = vim.diagnostic.severity.ERROR }) == 0
  end, 50), 'errors remain: ' .. vim.inspect(vim.diagnostic.get(buf)))
end)

local function wait_for(fn)
  local value
  fn(function(v)
    value = v
  end)
  assert(vim.wait(TIMEOUT, function()
    return value ~= nil
  end, 50), 'no result within ' .. TIMEOUT .. ' ms')
  return value
end

if clean then
  -- The lens on `main` opens the preview: it needs the error-free program.
  check('vim.lsp.codelens shows the lenses; their server commands run', function()
    vim.lsp.codelens.refresh({ bufnr = buf })
    local lenses
    assert(vim.wait(TIMEOUT, function()
      lenses = vim.lsp.codelens.get(buf)
      return #lenses > 0
    end, 50), 'vim.lsp.codelens.get() stayed empty')
    local advertised = vim.tbl_get(client.server_capabilities, 'executeCommandProvider', 'commands') or {}
    local ran = 0
    for _, lens in ipairs(lenses) do
      local cmd = lens.command
      if cmd and vim.tbl_contains(advertised, cmd.command) then
        request('workspace/executeCommand', { command = cmd.command, arguments = cmd.arguments })
        ran = ran + 1
      end
    end
    say(('     %d lenses, %d server commands run'):format(#lenses, ran))
    assert(ran > 0, 'no lens runs a server command: ' .. vim.inspect(lenses))
  end)

  check(':MimicCompile json opens the tracks in a new buffer', function()
    local out = wait_for(function(done)
      mimic.compile(buf, 'json', nil, done)
    end)
    local text = table.concat(vim.api.nvim_buf_get_lines(out, 0, -1, false), '\n')
    assert(text:find('"jaw"') and text:find('"eyelid_right"'), 'tracks lack jaw/eyelid_right: ' .. text:sub(1, 200))
    assert(text:find('"rate":%s*30[,}%s]'), "not at mimic.toml's rate 30: " .. text:sub(1, 120))
    vim.cmd('only')
    vim.api.nvim_set_current_buf(buf)
  end)

  check(':MimicCompile csv with an output file writes it', function()
    local target = dir .. '/tracks.csv'
    local written = wait_for(function(done)
      mimic.compile(buf, 'csv', target, done)
    end)
    assert(vim.fn.filereadable(written) == 1, 'not written: ' .. tostring(written))
    local text = table.concat(vim.fn.readfile(written), '\n')
    assert(text:find('jaw'), 'csv lacks jaw: ' .. text:sub(1, 200))
  end)

  check(':MimicCompile gltf writes a .glb beside the program', function()
    local written = wait_for(function(done)
      mimic.compile(buf, 'gltf', nil, done)
    end)
    assert(written:match('%.glb$'), 'not a .glb: ' .. tostring(written))
    local f = assert(io.open(written, 'rb'))
    local magic = f:read(4)
    f:close()
    assert(magic == 'glTF', 'not a binary glTF: ' .. tostring(magic))
  end)

  check(':MimicCompile livelink opens a Live Link Face take', function()
    local out = wait_for(function(done)
      mimic.compile(buf, 'livelink', nil, done)
    end)
    local first = vim.api.nvim_buf_get_lines(out, 0, 1, false)[1] or ''
    assert(first:find('^Timecode,BlendShapeCount,EyeBlinkLeft'), 'not a take: ' .. first:sub(1, 120))
    vim.cmd('only')
    vim.api.nvim_set_current_buf(buf)
  end)

  check('the user command :MimicCompile opens the tracks', function()
    local before = #vim.api.nvim_list_bufs()
    vim.cmd('MimicCompile json')
    local out
    assert(vim.wait(TIMEOUT, function()
      out = vim.api.nvim_get_current_buf()
      return #vim.api.nvim_list_bufs() > before and out ~= buf
    end, 50), ':MimicCompile opened no buffer')
    local text = table.concat(vim.api.nvim_buf_get_lines(out, 0, -1, false), '\n')
    assert(text:find('"jaw"'), 'no tracks: ' .. text:sub(1, 120))
    vim.cmd('only')
    vim.api.nvim_set_current_buf(buf)
  end)

  check('mimic.compile without arguments (as Helix sends it) compiles the program last used', function()
    -- Asked about the program: it is the one used last.
    request('textDocument/hover', { textDocument = { uri = uri }, position = { line = 0, character = 0 } })
    local resp = client:request_sync('workspace/executeCommand', { command = 'mimic.compile' }, TIMEOUT, buf)
    assert(resp and not resp.err, vim.inspect(resp))
    local text = resp.result and resp.result.text or ''
    assert(text:find('"eyelid_right"') and text:find('"rate":%s*30[,}%s]'), 'not the program: ' .. text:sub(1, 120))
  end)

  check('mimic.plot returns an SVG', function()
    local svg = wait_for(function(done)
      mimic.plot(buf, done)
    end)
    local text = table.concat(vim.fn.readfile(svg), '\n')
    assert(text:find('<svg'), 'not an SVG: ' .. text:sub(1, 200))
  end)

  check(':MimicPreview opens the page and sends the cursor', function()
    local opened
    local ui_open = vim.ui.open
    vim.ui.open = function(url)
      opened = url
      return nil, nil
    end
    local sent = {}
    local notify = client.notify
    client.notify = function(self, method, params)
      if method == 'mimic/previewCursor' then
        table.insert(sent, params)
      end
      return notify(self, method, params)
    end
    vim.cmd('MimicPreview')
    assert(vim.wait(TIMEOUT, function()
      return opened ~= nil
    end, 50), 'vim.ui.open was not called')
    vim.ui.open = ui_open
    assert(opened:match('^http://127%.0%.0%.1:%d+/%x+/$'), 'not a preview URL: ' .. opened)
    say('     ' .. opened)
    local line, col = find('jaw <in=5,hold=15,exp')
    vim.api.nvim_win_set_cursor(0, { line + 1, col + 2 })
    vim.api.nvim_exec_autocmds('CursorMoved', { buffer = buf })
    assert(vim.wait(TIMEOUT, function()
      return #sent > 0
    end, 20), 'no mimic/previewCursor sent')
    client.notify = notify
    assert(sent[1].textDocument.uri == uri, vim.inspect(sent[1]))
    assert(sent[1].position.line == line and sent[1].position.character == col + 2, vim.inspect(sent[1]))
  end)

  --- The error diagnostics of `b` with code `code`, once there are some.
  local function wait_code(b, code, present)
    local found
    local ok = vim.wait(TIMEOUT, function()
      found = {}
      for _, d in ipairs(vim.diagnostic.get(b, { severity = vim.diagnostic.severity.ERROR })) do
        if d.code == code then
          table.insert(found, d)
        end
      end
      return (#found > 0) == present
    end, 50)
    local all = vim.inspect(vim.tbl_map(function(d)
      return ('%d:%d %s %s'):format(d.lnum + 1, d.col + 1, tostring(d.code), d.message)
    end, vim.diagnostic.get(b)))
    assert(ok, (present and 'no ' or 'still ') .. code .. ' on buffer ' .. b .. ' after ' .. TIMEOUT .. ' ms: ' .. all)
    return found
  end

  --- Records what the plugin sends as workspace/didChangeWatchedFiles.
  local watched = {}
  local notify = client.notify
  client.notify = function(self, method, params)
    if method == 'workspace/didChangeWatchedFiles' then
      table.insert(watched, params)
    end
    return notify(self, method, params)
  end

  local xbuf
  check('.xpr: the buffer attaches to the same server and gets its diagnostics', function()
    vim.cmd.edit(vim.fn.fnameescape(dir .. '/smile.xpr'))
    xbuf = vim.api.nvim_get_current_buf()
    assert(vim.bo[xbuf].filetype == 'mimic_xpr', 'filetype is ' .. vim.bo[xbuf].filetype)
    assert(vim.wait(TIMEOUT, function()
      return mimic.client(xbuf) ~= nil
    end, 50), 'mimic-ls did not attach to the .xpr buffer')
    assert(mimic.client(xbuf).id == client.id, 'a second server started for the .xpr')
    -- An edit (not saved) reaches the server as the buffer's text.
    vim.api.nvim_buf_set_lines(xbuf, 1, 2, false, { 'jaw' })
    local d = wait_code(xbuf, 'E0401', true)[1]
    assert(d.lnum == 1, 'E0401 on line ' .. (d.lnum + 1))
    wait_code(buf, 'E0404', true)
    vim.api.nvim_buf_set_lines(xbuf, 0, -1, false, xpr_good)
    wait_code(buf, 'E0404', false)
    wait_code(xbuf, 'E0401', false)
  end)

  check('.xpr: diagnostics after :write of the attached buffer', function()
    assert(xbuf, 'no .xpr buffer')
    vim.api.nvim_buf_set_lines(xbuf, 0, -1, false, { 'jaw 0.2', 'eyelid_left' })
    vim.cmd('silent write')
    local d = wait_code(xbuf, 'E0401', true)[1]
    assert(d.lnum == 1, 'E0401 on line ' .. (d.lnum + 1))
    wait_code(buf, 'E0404', true)
    vim.api.nvim_buf_set_lines(xbuf, 0, -1, false, xpr_good)
    vim.cmd('silent write')
    wait_code(xbuf, 'E0401', false)
    wait_code(buf, 'E0404', false)
  end)

  check('.xpr written while not attached: the server re-reads it (didChangeWatchedFiles)', function()
    assert(xbuf, 'no .xpr buffer')
    -- Closed for the server: from now on it reads the file on disk, and
    -- only a watched-files event tells it that the file changed.
    vim.lsp.buf_detach_client(xbuf, client.id)
    assert(vim.wait(TIMEOUT, function()
      return mimic.client(xbuf) == nil
    end, 50), 'the .xpr buffer is still attached')
    watched = {}
    vim.api.nvim_buf_set_lines(xbuf, 0, -1, false, { 'jaw 0.2 0.3' })
    vim.cmd('silent write')
    assert(#watched == 1, #watched .. ' didChangeWatchedFiles sent on :write')
    local change = watched[1].changes[1]
    assert(change.uri == vim.uri_from_fname(dir .. '/smile.xpr') and change.type == 2, vim.inspect(watched[1]))
    wait_code(buf, 'E0404', true)
    vim.api.nvim_buf_set_lines(xbuf, 0, -1, false, xpr_good)
    vim.cmd('silent write')
    wait_code(buf, 'E0404', false)
  end)

  check('mimic.toml written: the server re-reads the project (E0701 and back)', function()
    vim.cmd.edit(vim.fn.fnameescape(dir .. '/mimic.toml'))
    local tbuf = vim.api.nvim_get_current_buf()
    watched = {}
    vim.api.nvim_buf_set_lines(tbuf, 0, -1, false, { 'rate = 30', 'profile = "nope"' })
    vim.cmd('silent write')
    assert(#watched == 1 and watched[1].changes[1].uri == vim.uri_from_fname(dir .. '/mimic.toml'), vim.inspect(watched))
    -- Published in mimic.toml (not attached: Neovim keeps it by URI), not
    -- at 1:1 of the program.
    local d = wait_code(tbuf, 'E0701', true)[1]
    local related = vim.tbl_get(d, 'user_data', 'lsp', 'relatedInformation') or {}
    local names = vim.tbl_map(function(r)
      return r.location.uri
    end, related)
    assert(vim.tbl_contains(names, uri), 'the program is no related location: ' .. vim.inspect(related))
    wait_code(buf, 'E0701', false)
    vim.api.nvim_buf_set_lines(tbuf, 0, -1, false, toml_good)
    vim.cmd('silent write')
    wait_code(tbuf, 'E0701', false)
  end)
  client.notify = notify
end

vim.fn.delete(dir, 'rf')
finish()
