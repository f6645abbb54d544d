-- indentexpr for MIMIC: see indent/mimic.lua.
local M = {}

-- Net number of brackets a line opens, ignoring strings and comments.
function M.balance(line)
  line = line:gsub('"[^"]*"', ''):gsub('//.*$', ''):gsub('/%*.-%*/', '')
  local n = 0
  for c in line:gmatch('[%{%[%(<%}%]%)>]') do
    if c:match('[%{%[%(<]') then
      n = n + 1
    else
      n = n - 1
    end
  end
  return n
end

function M.indentexpr(lnum)
  lnum = lnum or vim.v.lnum
  local prev = vim.fn.prevnonblank(lnum - 1)
  if prev == 0 then
    return 0
  end
  local sw = vim.fn.shiftwidth()
  local prev_line = vim.fn.getline(prev)
  local indent = vim.fn.indent(prev)
  -- A previous line that starts with closers was already outdented for them.
  local leading = #(prev_line:match('^%s*([%}%]%)>]*)') or '')
  local opened = M.balance(prev_line) + leading
  if opened > 0 then
    indent = indent + sw
  elseif opened < 0 then
    indent = indent + opened * sw
  end
  local closers = #(vim.fn.getline(lnum):match('^%s*([%}%]%)>]*)') or '')
  return math.max(0, indent - closers * sw)
end

return M
