% differential test: lists append
% append/3 in every mode

%? append(X, Y, [1,2,3])
%? append([a,b], [c], L)
%? append(X, [c], [a,b,c])
%? append([1], X, [1,2])
%? append(X, Y, Z), !
