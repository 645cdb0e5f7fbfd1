% differential test: graph paths
edge(a, b). edge(b, c). edge(a, c). edge(c, d). edge(b, d).
path(X, X, [X]).
path(X, Y, [X|P]) :- edge(X, Z), path(Z, Y, P).
reach(X, Y) :- edge(X, Y).
reach(X, Y) :- edge(X, Z), reach(Z, Y).

%? path(a, d, P)
%? findall(Y, reach(a, Y), L)
%? reach(d, X)
%? setof_free(X) = setof_free(X)
