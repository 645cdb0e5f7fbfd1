% differential test: standard order

%? compare(O, 1, 1.0)
%? compare(O, a, b)
%? compare(O, f(a), g)
%? compare(O, f(b), f(a, a))
%? msort([b, "b", 1, 1.0, f(x), a, [], [a], -3, 2.5], L)
%? 1 @< a
%? f(a) @> a
%? a @=< a
%? [] @< a
%? f(a, b) @< g(a)
%? X = f(_), X == X
%? a == 'a'
%? f(X) \== f(Y)
%? sort([f(2), f(1), g(0), f(1)], L)
%? keysort([b-1, a-2, b-0, a-1], L)
%? sort(1, @<, [f(2,a), f(1,b), f(2,c)], L)
%? sort(1, @=<, [f(2,a), f(1,b), f(2,c)], L)
