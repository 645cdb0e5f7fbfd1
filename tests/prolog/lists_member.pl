% differential test: lists member

%? member(X, [a,b,c])
%? member(b, [a,b,c,b])
%? member(x, [a,b])
%? memberchk(X, [q,r])
%? member(X-Y, [1-a, 2-b])
