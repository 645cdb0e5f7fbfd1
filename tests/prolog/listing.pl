% differential test: listing/1 lays clauses out as SWI-Prolog does
app([], L, L).
app([H|T], L, [H|R]) :- app(T, L, R).
max(X, Y, Z) :- ( X >= Y -> Z = X ; Z = Y ).
q(1). q(2).
r(3).
s(_). t(_).
u :- true.
v :- a, (b -> c ; d -> e ; f), g.
a. b. c. d. e. f. g.
x(X) :- ( X == 1 -> true ; X == 2 ), y.
y :- ( a , b ; c ).
z :- \+ ( a, b ).
k(X) :- q(X), \+ r(X), ( s(X) ; t(X) ), findall(Y, q(Y), _L), atom(X), !.
qq(X) :- ( q(X) ; r(X) ; s(X) ).
ss(X) :- ( q(X), r(X) -> q(X), r(X) ; q(X) ).
tt :- ( q(1) -> ( q(2) -> q(3) ; q(4) ) ; q(5) ).
uu(X) :- q(X), Y is X * 2 + 1, Z = f(Y, 'A b', "str", [1, 2, 3]), atom(Z).
ops(X) :- X = (a :- b, c), X \= - 1, X \== 1 - -1, X @< f(-).
foo(X, Y) :- bar(X).
foo(X) :- bar(X), X > 1.
bar(_).
bar(f(A, B, A)).
neg(X) :- \+ q(X), \+ \+ r(X).
long(A, B, C) :- app(A, B, AB), app(AB, C, ABC), app(ABC, [x, y, z], _), q(1), q(2).

%? listing(app)
%? listing(app/3)
%? listing(max/3)
%? listing(q)
%? listing(s)
%? listing(u)
%? listing(v)
%? listing(x)
%? listing(y)
%? listing(z)
%? listing(k)
%? listing(qq)
%? listing(ss)
%? listing(tt)
%? listing(uu)
%? listing(ops)
%? listing(foo)
%? listing(foo/2)
%? listing(bar)
%? listing(neg)
%? listing(long)
