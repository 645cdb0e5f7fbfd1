% differential test: cut basic
max(X, Y, X) :- X >= Y, !.
max(_, Y, Y).
first([H|_], H) :- !.
a(1). a(2). a(3).
b(X) :- a(X), !.
c(X) :- a(X), X > 1, !.
d(X, Y) :- a(X), !, a(Y).
e(X) :- ( a(X), ! ; X = none ).
f(X) :- a(X).
f(4).
g(X) :- f(X), X > 2, !.

%? max(3, 5, M)
%? max(5, 3, M)
%? first([a,b], X)
%? b(X)
%? c(X)
%? d(X, Y)
%? e(X)
%? g(X)
