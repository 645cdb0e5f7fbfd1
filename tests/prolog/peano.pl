% differential test: peano
nat(0). nat(s(X)) :- nat(X).
plus(0, Y, Y). plus(s(X), Y, s(Z)) :- plus(X, Y, Z).
times(0, _, 0). times(s(X), Y, Z) :- times(X, Y, W), plus(W, Y, Z).

%? plus(s(0), s(s(0)), Z)
%? plus(X, Y, s(s(0)))
%? times(s(s(0)), s(s(s(0))), Z)
%? nat(X), X = s(s(_)), !
