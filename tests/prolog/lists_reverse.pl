% differential test: lists reverse

%? reverse([1,2,3], R)
%? reverse(R, [a,b])
%? reverse([], R)
%? reverse([1,[2,3],4], R)
