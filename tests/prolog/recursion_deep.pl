% differential test: recursion deep
count(0) :- !.
count(N) :- N1 is N-1, count(N1).
len([], 0).
len([_|T], N) :- len(T, N0), N is N0+1.
mk(0, []) :- !.
mk(N, [N|T]) :- N1 is N-1, mk(N1, T).

%? count(300000)
%? mk(200000, L), len(L, N)
%? numlist(1, 200000, L), length(L, N), last(L, X)
%? findall(X, between(1, 100000, X), L), sum_list(L, S)
%? numlist(1, 100000, L0), reverse(L0, L), msort(L, S), nth1(1, S, X), length(S, N)
