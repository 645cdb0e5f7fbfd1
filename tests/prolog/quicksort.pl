% differential test: quicksort
qsort([], []).
qsort([H|T], S) :- partition(H, T, L, G), qsort(L, SL), qsort(G, SG), append(SL, [H|SG], S).
partition(_, [], [], []).
partition(P, [X|Xs], [X|L], G) :- X =< P, !, partition(P, Xs, L, G).
partition(P, [X|Xs], L, [X|G]) :- partition(P, Xs, L, G).

%? qsort([3,1,4,1,5,9,2,6], S)
%? qsort([], S)
%? numlist(1, 300, L), reverse(L, R), qsort(R, S), nth1(150, S, X)
