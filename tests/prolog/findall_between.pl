% differential test: findall between
p(1,a). p(2,b). p(3,a).

%? findall(X, p(X, a), L)
%? findall(X-Y, p(X, Y), L)
%? findall(X, p(X, z), L)
%? findall(X, member(X, [c,b,a]), L, [end])
%? between(1, 5, X)
%? between(3, 3, X)
%? between(5, 1, X)
%? between(1, inf, X), X > 3, !
%? between(1, 3, 2)
%? aggregate_all(count, p(_, a), N)
%? aggregate_all(sum(X), p(X, _), S)
%? aggregate_all(max(X), p(X, _), M)
%? aggregate_all(bag(Y), p(_, Y), B)
%? aggregate_all(set(Y), p(_, Y), B)
%? forall(p(X, _), X > 0)
%? forall(p(X, _), X > 1)
%? findall(X, between(1, 3, X), [A|B])
