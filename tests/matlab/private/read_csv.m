function t = read_csv(path)
% READ_CSV  A numeric CSV with a header line as a struct of columns (str2double: exact for the
% shortest round-trip decimals wflab writes).
text = fileread(path);
lines = strsplit(strtrim(text), "\n");
names = strsplit(strtrim(lines{1}), ',');
rows = numel(lines) - 1;
vals = zeros(rows, numel(names));
for r = 1:rows
  vals(r, :) = str2double(strsplit(strtrim(lines{r + 1}), ','));
end
t = struct();
for c = 1:numel(names)
  t.(names{c}) = vals(:, c);
end
end
