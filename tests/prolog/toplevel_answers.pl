% differential test: answers as the top level prints them (spacing, joined
% bindings, fresh variables, and the max_depth(10) cut)
nums([1,2,3,4,5,6,7,8,9,10,11,12]).
deep(0, a) :- !.
deep(N, f(T)) :- N1 is N - 1, deep(N1, T).
sum(0, 1) :- !.
sum(N, S + 1) :- N1 is N - 1, sum(N1, S).
rsum(0, 1) :- !.
rsum(N, 1 - S) :- N1 is N - 1, rsum(N1, S).
nest(0, a) :- !.
nest(N, [T]) :- N1 is N - 1, nest(N1, T).

%? X = f(A, B), Y = [1, 2, 3]
%? nums(L)
%? nums(L), L = [_|T]
%? length(L, 9)
%? length(L, 10)
%? length(L, 3)
%? X = [a|B]
%? nums(L), X = [L]
%? deep(8, T)
%? deep(9, T)
%? deep(10, T)
%? deep(12, T)
%? sum(12, S)
%? sum(9, S)
%? rsum(12, S)
%? nest(12, T)
%? nest(9, T)
%? X = a:b:c:d:e:f:g:h:i:j:k:l:m
%? X = (a, b, c, d, e, f, g, h, i, j, k, l, m)
%? X = {a, b, c}
%? X = - - - - - - - - - - - - a
%? X = Y
%? X = Y, Y = Z
%? X = Y, Z = 1
%? X = 1, Y = X
%? X = f(Y), Y = Z
%? X = Y, Y = Z, W = f(X)
%? copy_term(f(A, B, B, A), X)
%? copy_term(g(A, B)-g(B, A), X-Y)
%? copy_term([A|B]-B-A, X)
%? X = f(_, _, Y)
%? copy_term(f(A, A, B), X), Y = g(B)
%? X = "a long string that goes on and on past any limit of depth or length"
%? X = [f(a), f(a), f(a), f(a), f(a), f(a), f(a), f(a), f(a), f(a), f(a)]
%? X = (a :- b ; c -> d), Y = (a, b ; c), Z = [a-1, b=2], W = f((a, b))
%? X = (:-)
%? X = (-)
%? X = [-, (:-)]
%? X = f(-, a)
%? X = 1.0e10, Y = -0.0, Z = 1.5e-7
%? X = f(A), Y = A
%? X = 'hello'(world), Y = 'Hello'(world), Z = []
%? X = (a = b), Y = (a \= b), Z = (a is b), W = (\+ a)
%? X = f((a;b)), Z = f((a:-b))
%? X = 1 - (-1), Y = 1 + (- 1), Z = - (- 1), W = 2 ** -1
%? true
%? fail
%? member(X, [a, f(Y), [Z|W]])
