% differential test: hanoi
hanoi(0, _, _, _, []) :- !.
hanoi(N, A, B, C, Moves) :- N1 is N-1, hanoi(N1, A, C, B, M1), hanoi(N1, C, B, A, M2), append(M1, [A-B|M2], Moves).

%? hanoi(3, a, b, c, M)
%? hanoi(10, a, b, c, M), length(M, L)
