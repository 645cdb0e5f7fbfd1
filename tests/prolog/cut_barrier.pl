% differential test: cut barrier
a(1). a(2). a(3).
t1(X) :- call((a(X), !)).
t2(X) :- ( a(X), ! -> true ; true ).
t3(X) :- \+ \+ (a(X), !), a(X).
t4(X) :- findall(Y, (a(Y), !), X).
t5(X) :- a(X), ( X > 1 -> ! ; true ).
t6(X) :- G = (a(X), !), G.
t7(X) :- once(a(X)).
t8(X) :- ( true ; X = 0 ), a(X), !.
t9(X) :- forall(a(Y), Y > 0), X = ok.
t10(X) :- a(X) ; X = 9.

%? t1(X)
%? t2(X)
%? t3(X)
%? t4(X)
%? t5(X)
%? t6(X)
%? t7(X)
%? t8(X)
%? t9(X)
%? t10(X)
%? a(X), !, a(Y)
