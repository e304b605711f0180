classdef wflab_handle < handle
  % WFLAB_HANDLE  A wflab object (a simulator or a steady solve) owned by the MEX gateway.
  %
  %   Made by wflab_simulator, wflab_load_state, wflab_run and wflab_steady; not by hand. The C++
  %   object lives as long as a variable refers to it: it is freed when the last one is cleared,
  %   reassigned or goes out of scope, or at once by delete(h). Copies (h2 = h) refer to the same
  %   object, as for any MATLAB handle class. Using a handle whose object is gone (after
  %   delete(h), or after `clear wflab_mex` / `clear all`, which free every wflab object) raises
  %   the error wflab:handle; it never reaches freed memory.
  properties (SetAccess = private)
    id    % uint64: the key of the C++ object in wflab_mex
    kind  % 'simulator' or 'steady'
  end
  methods
    function obj = wflab_handle(id, kind)
      obj.id = id;
      obj.kind = kind;
    end
    function delete(obj)
      % DELETE  Frees the C++ object now; the handle is stale afterwards (wflab:handle on use).
      if ~isempty(obj.id)
        try
          wflab_mex('free', obj.id);
        catch
          % A destructor must not throw; an object that is already gone needs no freeing.
        end
      end
    end
    function disp(obj)
      fprintf('  wflab %s handle\n', obj.kind);
    end
  end
end
