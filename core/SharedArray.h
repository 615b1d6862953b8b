// An attribute array shared between values: copies share one buffer, a write detaches.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace rf {

namespace detail {

/// The vectors that SharedArray::recycled handed out and whose last owner let them go, kept for
/// the next recycled call of the same size: a stage run frame after frame (or after an upstream
/// stage whose output of that size is no longer read) writes into that vector instead of
/// zero-filling a new one on one thread. At most kKept per element type and kBytes in all; the
/// oldest goes first (so a large mesh keeps at most 256 MiB of them, in its Vec4 and Vec3
/// arrays). Never destroyed, so a buffer released at exit still finds it.
template <class T> class VectorPool {
public:
    static constexpr size_t kKept = 2;
    static constexpr size_t kBytes = size_t(128) << 20;
    static VectorPool& instance() {
        static VectorPool* pool = new VectorPool; // lives to the end of the process
        return *pool;
    }
    /// A kept vector of exactly n elements (taken out of the pool), or null.
    std::vector<T>* take(size_t n) {
        const std::lock_guard<std::mutex> lock(mutex_);
        for (size_t i = 0; i < kept_.size(); ++i)
            if (kept_[i]->size() == n) {
                std::vector<T>* v = kept_[i];
                kept_.erase(kept_.begin() + std::ptrdiff_t(i));
                bytes_ -= v->capacity() * sizeof(T);
                return v;
            }
        return nullptr;
    }
    /// Keeps v (deleting the oldest kept ones to make room), or deletes it when it alone is
    /// above the byte limit.
    void give(std::vector<T>* v) {
        const size_t bytes = v->capacity() * sizeof(T);
        std::vector<std::vector<T>*> drop;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            if (bytes > kBytes) {
                drop.push_back(v);
            } else {
                while (!kept_.empty() && (kept_.size() >= kKept || bytes_ + bytes > kBytes)) {
                    bytes_ -= kept_.front()->capacity() * sizeof(T);
                    drop.push_back(kept_.front());
                    kept_.erase(kept_.begin());
                }
                kept_.push_back(v);
                bytes_ += bytes;
            }
        }
        for (std::vector<T>* d : drop) // freed outside the lock
            delete d;
    }

private:
    std::mutex mutex_;
    std::vector<std::vector<T>*> kept_; // oldest first
    size_t bytes_ = 0;
};

} // namespace detail

/// @brief A contiguous array with implicit sharing (copy-on-write), like Qt's containers.
/// Copying a SharedArray shares its buffer (a reference count, no element copied). Const access
/// (operator[], size, data, begin/end, the conversion to const std::vector&) only reads. Every
/// non-const access (non-const operator[], begin/end, data, push_back, resize, assign, clear,
/// insert, mut()) first detaches: the buffer is copied when another array still shares it and
/// taken over when this array is its only owner. Empty by default (no buffer).
///
/// Detaching is not thread-safe on one object: a loop that writes, and every parallel loop,
/// takes a mutable pointer once (`T* out = array.mutableData()`) before it starts. Read through
/// a const reference (`const Mesh&`, std::as_const) so a read never copies a shared buffer.
template <class T> class SharedArray {
public:
    using value_type = T;
    using size_type = std::size_t;
    using difference_type = std::ptrdiff_t;
    using reference = T&;
    using const_reference = const T&;
    using pointer = T*;
    using const_pointer = const T*;
    using iterator = T*;
    using const_iterator = const T*;
    using Vector = std::vector<T>;

    SharedArray() = default;
    SharedArray(const SharedArray&) = default;
    SharedArray(SharedArray&&) noexcept = default;
    SharedArray& operator=(const SharedArray&) = default;
    SharedArray& operator=(SharedArray&&) noexcept = default;

    // Implicit from a vector (copied, or taken over when moved) and from a braced list, so
    // `mesh.indices = std::move(tris)` and `mesh.colors = {c0, c1}` keep working.
    SharedArray(Vector v) { adopt(std::move(v)); }
    SharedArray(std::initializer_list<T> list) { adoptList(list); }
    explicit SharedArray(size_type n, const T& value = T()) { adopt(Vector(n, value)); }
    template <class It, class = typename std::iterator_traits<It>::iterator_category>
    SharedArray(It first, It last) {
        adopt(Vector(first, last));
    }

    /// n elements whose values are unspecified (a recycled vector's old ones, or zeros): for a
    /// producer that then writes every element, through mutableData(). When the last array
    /// sharing the buffer lets it go, it returns to the pool (detail::VectorPool) instead of
    /// being freed.
    static SharedArray recycled(size_type n) {
        SharedArray a;
        if (n == 0)
            return a;
        Vector* v = detail::VectorPool<T>::instance().take(n);
        if (!v)
            v = new Vector(n);
        a.buffer_ = std::shared_ptr<const Vector>(v, [](const Vector* p) {
            detail::VectorPool<T>::instance().give(const_cast<Vector*>(p));
        });
        return a;
    }

    // --- reading ---
    size_type size() const { return buffer_ ? buffer_->size() : 0; }
    bool empty() const { return size() == 0; }
    const T* data() const { return buffer_ ? buffer_->data() : nullptr; }
    const T* begin() const { return data(); }
    const T* end() const { return data() + size(); }
    const T* cbegin() const { return begin(); }
    const T* cend() const { return end(); }
    const T& operator[](size_type i) const { return (*buffer_)[i]; }
    const T& at(size_type i) const { return vec().at(i); }
    const T& front() const { return buffer_->front(); }
    const T& back() const { return buffer_->back(); }
    size_type capacity() const { return buffer_ ? buffer_->capacity() : 0; }
    /// The elements as a vector (a shared empty one when there is no buffer).
    const Vector& vec() const { return buffer_ ? *buffer_ : emptyVector(); }
    operator const Vector&() const { return vec(); }
    /// The shared buffer itself (null when empty), for values that keep it.
    std::shared_ptr<const Vector> shared() const { return buffer_; }
    /// True when both arrays read the same buffer (a copy that neither has written to).
    bool sharesWith(const SharedArray& other) const {
        return buffer_ != nullptr && buffer_ == other.buffer_;
    }
    /// How many arrays share the buffer (0 when empty).
    long useCount() const { return buffer_.use_count(); }

    // --- writing: each detaches first ---
    /// The elements as a vector this array alone owns.
    Vector& mut() {
        if (!buffer_) {
            buffer_ = std::make_shared<Vector>();
        } else if (buffer_.use_count() != 1) {
            buffer_ = std::make_shared<Vector>(*buffer_);
        } else {
            // The last other owner may have released it on another thread: see its writes.
            std::atomic_thread_fence(std::memory_order_acquire);
        }
        // Every buffer is created non-const by this class, so writing through it is defined.
        return const_cast<Vector&>(*buffer_);
    }
    T* mutableData() { return mut().data(); }
    T* data() { return mutableData(); }
    T* begin() { return mutableData(); }
    T* end() {
        Vector& v = mut();
        return v.data() + v.size();
    }
    T& operator[](size_type i) { return mut()[i]; }
    T& front() { return mut().front(); }
    T& back() { return mut().back(); }

    /// Replaces the contents by `n` copies of `value`; a shared buffer is left to its other
    /// owners rather than copied first.
    void assign(size_type n, const T& value) {
        release();
        mut().assign(n, value);
    }
    template <class It, class = typename std::iterator_traits<It>::iterator_category>
    void assign(It first, It last) {
        Vector v(first, last);
        adopt(std::move(v));
    }
    void assign(std::initializer_list<T> list) { adoptList(list); }
    void clear() { buffer_.reset(); }
    void reserve(size_type n) {
        if (n > capacity())
            mut().reserve(n);
    }
    void resize(size_type n) {
        if (n != size())
            mut().resize(n);
    }
    void resize(size_type n, const T& value) {
        if (n != size())
            mut().resize(n, value);
    }
    void push_back(const T& value) { mut().push_back(value); }
    void push_back(T&& value) { mut().push_back(std::move(value)); }
    template <class... Args> T& emplace_back(Args&&... args) {
        return mut().emplace_back(std::forward<Args>(args)...);
    }
    void pop_back() { mut().pop_back(); }
    void swap(SharedArray& other) noexcept { buffer_.swap(other.buffer_); }
    /// `pos` may come from a const or a non-const begin()/end() of this array.
    template <class It, class = typename std::iterator_traits<It>::iterator_category>
    T* insert(const T* pos, It first, It last) {
        const auto offset = pos - std::as_const(*this).data();
        Vector& v = mut();
        return v.data() + (v.insert(v.begin() + offset, first, last) - v.begin());
    }
    T* insert(const T* pos, std::initializer_list<T> list) {
        return insert(pos, list.begin(), list.end());
    }
    T* insert(const T* pos, const T& value) {
        const auto offset = pos - std::as_const(*this).data();
        Vector& v = mut();
        return v.data() + (v.insert(v.begin() + offset, value) - v.begin());
    }
    /// Appends every element of `other`.
    void append(const SharedArray& other) {
        if (other.empty())
            return;
        if (empty()) {
            *this = other; // nothing to concatenate: share
            return;
        }
        Vector& v = mut();
        v.insert(v.end(), other.begin(), other.end());
    }

    friend bool operator==(const SharedArray& a, const SharedArray& b) {
        return a.buffer_ == b.buffer_ || std::equal(a.begin(), a.end(), b.begin(), b.end());
    }
    friend bool operator==(const SharedArray& a, const Vector& b) {
        return std::equal(a.begin(), a.end(), b.begin(), b.end());
    }

private:
    std::shared_ptr<const Vector> buffer_; ///< null when empty; created non-const

    static const Vector& emptyVector() {
        static const Vector kEmpty;
        return kEmpty;
    }
    void adopt(Vector&& v) {
        if (v.empty())
            buffer_.reset();
        else
            buffer_ = std::make_shared<Vector>(std::move(v));
    }
    // Built in place: a temporary vector moved in trips GCC 12's -Wfree-nonheap-object.
    void adoptList(std::initializer_list<T> list) {
        if (list.size() == 0)
            buffer_.reset();
        else
            buffer_ = std::make_shared<Vector>(list);
    }
    void release() {
        if (buffer_ && buffer_.use_count() != 1)
            buffer_.reset();
    }
};

} // namespace rf
