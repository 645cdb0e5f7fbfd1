% terms deeper than the top level's cut
deep(0, a) :- !.
deep(N, f(T)) :- N1 is N - 1, deep(N1, T).
attached(hook, handle).
