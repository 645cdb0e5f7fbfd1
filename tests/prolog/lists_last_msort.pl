% differential test: lists last msort

%? last([1,2,3], X)
%? last([], X)
%? msort([c,a,b,a], L)
%? msort([f(b), 2, a, 1.0, "s", g(a,b), [x], 1], L)
%? sort([c,a,b,a], L)
%? sort(0, @>=, [1,3,2,3], L)
%? predsort([O,A,B]>>compare(O,A,B), [c,a,b], L)
