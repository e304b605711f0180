function assert_bits(got, want, what)
% ASSERT_BITS  Fails unless got and want are the same doubles, bit for bit (and the same size).
if ~isequal(size(got), size(want))
  error('test:fail', '%s: size %s, expected %s', what, mat2str(size(got)), mat2str(size(want)));
end
d = find(typecast(got(:), 'uint64') ~= typecast(want(:), 'uint64'), 1);
if ~isempty(d)
  error('test:fail', '%s: entry %d is %.17g, expected %.17g (not bit-identical)', what, d, got(d), want(d));
end
end
