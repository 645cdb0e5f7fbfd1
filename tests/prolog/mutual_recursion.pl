% differential test: mutual recursion
even(0). even(N) :- N > 0, M is N-1, odd(M).
odd(N) :- N > 0, M is N-1, even(M).

%? even(10)
%? odd(7)
%? even(7)
%? findall(X, (between(0, 10, X), even(X)), L)
