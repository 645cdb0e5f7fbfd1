% differential test: unify

%? f(X, b) = f(a, Y)
%? f(X, X) = f(a, b)
%? X = f(Y), X \== a, !
%? [H|T] = [1,2,3]
%? f(A, g(B)) = f(g(B), A)
%? a \= b
%? f(X) \= f(a)
%? unify_with_occurs_check(X, f(X))
%? unify_with_occurs_check(X, f(Y))
%? X = Y, Y = 1
%? [A, B|C] = [1, 2]
