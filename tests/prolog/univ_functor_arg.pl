% differential test: univ functor arg

%? T =.. [f, a, b]
%? f(a, g(b)) =.. L
%? a =.. L
%? X =.. [1]
%? functor(f(a, b), N, A)
%? functor(T, g, 3)
%? functor(T, foo, 0)
%? functor([a], N, A)
%? functor(3, N, A)
%? arg(1, f(a, b), X)
%? arg(N, f(a, b), X)
%? arg(3, f(a, b), X)
%? copy_term(f(X, Y, X), C)
%? copy_term([A|B]-A, C)
%? T =.. [F|Args]
%? X = f(Y), functor(X, N, A)
