% differential test: call n
add(X, Y, Z) :- Z is X + Y.
twice(G, X, Z) :- call(G, X, Y), call(G, Y, Z).
inc(X, Y) :- Y is X + 1.

%? call(add(1), 2, Z)
%? twice(inc, 1, Z)
%? maplist(inc, [1,2,3], L)
%? foldl(add, [1,2,3], 0, S)
%? G = member(X), call(G, [a,b])
%? call(atom_length, abc, N)
%? maplist([X,Y]>>(Y is X * 2), [1,2], L)
%? call((X = 1 ; X = 2))
%? call(',', X = 1, Y = 2)
%? ignore(fail)
%? once(member(X, [c,d]))
