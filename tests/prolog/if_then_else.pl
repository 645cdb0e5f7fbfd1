% differential test: if then else
cls(X, neg) :- X < 0, !.
cls(X, C) :- ( X =:= 0 -> C = zero ; X < 10 -> C = small ; C = big ).
sw(X, Y) :- ( X = a -> Y = 1 ; X = b -> Y = 2 ; Y = 3 ).
m(X) :- ( member(X, [1,2,3]) -> true ; X = 0 ).
n(X) :- ( member(X, [1,2,3]), X > 5 -> true ; X = none ).
o(X) :- ( member(X, [1,2]) *-> true ; X = none ).

%? cls(-3, C)
%? cls(0, C)
%? cls(5, C)
%? cls(50, C)
%? sw(b, Y)
%? sw(z, Y)
%? sw(X, Y)
%? m(X)
%? n(X)
%? ( fail -> X = 1 )
%? ( true -> X = 1 )
%? ( member(X, [a,b]) ; X = c )
