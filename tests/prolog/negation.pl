% differential test: negation
p(a). p(b). q(b).
r(X) :- p(X), \+ q(X).
s(X) :- \+ \+ X = a.
t(X) :- not(p(X)).

%? r(X)
%? s(Y)
%? s(b)
%? t(c)
%? t(a)
%? \+ member(z, [a,b])
%? \+ fail
%? \+ true
