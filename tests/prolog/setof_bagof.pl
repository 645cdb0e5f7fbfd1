% differential test: bagof/3 and setof/3, with ^ and free variables
age(peter, 7). age(ann, 11). age(pat, 8). age(tom, 5). age(mike, 11).
class(a, peter). class(b, ann). class(a, pat). class(b, tom). class(a, mike).
p(1, x, f(A)). p(2, y, g). p(3, x, h). p(1, y, g).
e(c). e(b). e(a). e(b).

%? bagof(N, age(N, A), L)
%? setof(N, age(N, A), L)
%? bagof(N, A^age(N, A), L)
%? setof(N, A^age(N, A), L)
%? setof(A-N, age(N, A), L)
%? setof(A, N^age(N, A), L)
%? bagof(N, age(N, 11), L)
%? bagof(N, age(N, 12), L)
%? setof(N, age(N, 12), L)
%? setof(C-Ns, setof(N, class(C, N), Ns), L)
%? bagof(N, C^A^(class(C, N), age(N, A), A > 6), L)
%? setof(N, C^A^(class(C, N), age(N, A), A > 6), L)
%? setof(K, C^(class(C, N), age(N, K)), L)
%? bagof(X, e(X), L)
%? setof(X, e(X), L)
%? bagof(X-Y, p(X, Y, Z), L)
%? bagof(X, p(X, Y, Z), L)
%? setof(X, Z^p(X, Y, Z), L)
%? bagof(X, member(X, []), L)
%? setof(X, member(X, [c, a, b, a]), L)
%? bagof(X, member(X-Y, [1-a, 2-b, 3-a]), L)
%? setof(Y-Xs, bagof(X, member(X-Y, [1-a, 2-b, 3-a]), Xs), L)
%? bagof(X, member(X-Y, [1-A, 2-B, 3-A]), L)
%? setof(X, (member(X, [3, 1, 2]), X > 1), L)
%? bagof(X, G, L)
%? bagof(X, 1, L)
%? findall(L, bagof(X, member(X, [a, b]), L), Ls)
%? aggregate_all(count, setof(N, age(N, A), L), C)
