% differential test: term inspection

%? term_variables(f(X, g(Y, X), Z), Vs)
%? numbervars(f(X, Y), 0, E)
%? copy_term(X-Y, A-B), A = 1
%? X = f(Y), Y = 1
%? T = f(a, B), setarg_free = setarg_free
%? succ(X, 4)
%? succ(3, X)
%? plus(2, X, 5)
%? succ(X, 0)
