function err = expect_error(fn, id, varargin)
% EXPECT_ERROR  Calls fn(); fails unless it raises error identifier `id` with a message that
% contains every string in varargin. Returns the error.
try
  fn();
catch err
  if ~strcmp(err.identifier, id)
    error('test:fail', 'expected error %s, got %s: %s', id, err.identifier, err.message);
  end
  for k = 1:numel(varargin)
    if isempty(strfind(err.message, varargin{k}))
      error('test:fail', 'the %s message does not name "%s": %s', id, varargin{k}, err.message);
    end
  end
  return;
end
error('test:fail', 'expected error %s, but the call succeeded', id);
end
